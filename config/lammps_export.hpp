// The LAMMPS bridge: a LAMMPS data file of a hopper state and an input
// script that runs it with the same walls, contact law, dt and gravity, for side-by-side
// checks and the throughput benchmark. Pure text generation: callers write the files
// (`clogmap export-lammps`, bench/throughput), so both share exactly one code path.
//
// What maps exactly and what does not is checked against the Debian LAMMPS (29 Sep 2021) by
// bench/lammps_contact_check.py and written into the script's header (lammps_export.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/config.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/simulation.hpp"

namespace clogmap::config {

enum class LammpsPairStyle {
  automatic,     // gran/hertz/history where it is the exact law, else granular
  hertz_history, // pair gran/hertz/history + fix wall/gran/region hertz/history
  granular,      // pair granular dmt|hertz/material + mindlin + viscoelastic|tsuji
};

// Parses "auto" | "gran/hertz/history" | "granular"; throws InputError("--pair-style", ...).
LammpsPairStyle parse_lammps_pair_style(const std::string& text);

// How the walls become LAMMPS fixes. `intersect`: one fix wall/gran/region on the intersection
// of every segment's solid (one contact at a corner, as clogmap). `per_segment`: one fix per
// solid the pile can touch (cone and throat slabs; reservoir slabs when a disk reaches above the
// cone top), as a LAMMPS user would write it: a disk at the orifice corner can feel both the
// cone and the throat wall there.
enum class LammpsWalls { intersect, per_segment };

// Parses "intersect" | "per-segment"; throws InputError("--walls", ...).
LammpsWalls parse_lammps_walls(const std::string& text);

// How the script's run ends. `steps`: after `nsteps` steps (benchmarks, side-by-side checks).
// `clog_rules`: by clogmap's discharge stop rules (docs/model.md §4), so that LAMMPS decides the
// outcome itself: at least ceil(0.95 N) out, or no exit for tau with the pile at rest, or the
// time cap. The rules are tested every few dozen microseconds of simulated time (between
// short `run`s); the script logs the exits to exits.clogmap and writes outcome.txt and
// final.dump at the end. Whether a stop with the pile at rest is `clogged` or `wall_stuck`
// needs the open-gap test across the orifice, which LAMMPS's input language cannot express:
// the reader of final.dump applies it (validate/lammps_clog.py).
enum class LammpsStop { steps, clog_rules };

// Parses "steps" | "clog-rules"; throws InputError("--stop", ...).
LammpsStop parse_lammps_stop(const std::string& text);

struct LammpsExportOptions {
  LammpsPairStyle pair_style = LammpsPairStyle::automatic;
  LammpsWalls walls = LammpsWalls::intersect;
  LammpsStop stop = LammpsStop::steps;
  std::string data_file_name = "data.clogmap";  // as read_data sees it, relative to the run dir
  std::int64_t steps = 0;    // default of the script's `nsteps` variable; 0: max_time_s / dt
  int thermo_every = 0;      // thermo output interval [steps]; 0: about 100 lines per run
  std::string provenance;    // one line for the headers (command, seed, ...)
  // With a fill record (clog_rules only): LAMMPS pours the record's batches itself by the fill's
  // rules (docs/model.md §4), removes the plug and discharges; the data file is the empty
  // hopper and LammpsExport::batch_files hold the batches. `particles` is still the filled
  // state: it gives the drain estimate.
  const engine::FillRecord* fill_record = nullptr;
};

struct LammpsExport {
  std::string data_file;     // atom_style sphere: id type diameter density x y z, + Velocities
  std::string input_script;  // in.clogmap
  std::vector<std::string> batch_files;  // batch_01.data, ... (with a fill record)
  std::string pair_style;    // "gran/hertz/history" or "granular" (what `automatic` chose)
  double dt_s;
  std::int64_t steps;
  std::vector<std::string> approximations;  // what does not match exactly, one line each
};

// The state `particles` (typically fill_only's, plug still in) exported with `config`'s law
// and `hopper`'s walls, plug removed at the start of the LAMMPS run. Throws InputError
// naming the field for a config LAMMPS cannot express with the requested pair style.
LammpsExport export_lammps(const engine::RunConfig& config, const engine::Hopper& hopper,
                           const engine::Particles& particles, const LammpsExportOptions& options = {});

// LAMMPS's Tsuji alpha, a polynomial in its damping coefficient (pair granular `damping tsuji`).
double lammps_tsuji_alpha(double coefficient);
// The coefficient whose LAMMPS polynomial gives `alpha` (clogmap's exact alpha(e)), so that the
// damping force matches exactly; clamped to [0, 1] where the polynomial cannot reach alpha.
double lammps_tsuji_coefficient_for_alpha(double alpha);

}  // namespace clogmap::config
