// File output of the CLI: atomic writes (temp name + rename) and LAMMPS text dumps.
#pragma once

#include <functional>
#include <string>

#include "engine/config.hpp"
#include "engine/hopper.hpp"
#include "engine/result.hpp"

namespace clogmap::cli {

// Writes `text` to `path` through a temporary file and a rename, so readers never see half.
void write_file_atomic(const std::string& path, const std::string& text);

// LAMMPS text dump (ITEM: ATOMS id type radius x y z vx vy vz, z = 0) that OVITO reads, with
// the `ITEM: TIME` header of LAMMPS's `dump_modify time yes` holding time_s [s].
std::string lammps_dump(const engine::Snapshot& snapshot, double time_s, double x_lo, double x_hi, double y_lo,
                        double y_hi);

// Writes a run's snapshots into dir: one dump per snapshot (<label>.lammpstrj, TIME = time
// since plug removal [s]) and snapshots.json beside them, which a dump cannot carry: the walls
// and plug, gravity, cohesion and density (what `clogmap render` draws and colours by), and
// the list of frames. Returns the number of dumps written.
std::size_t write_snapshots(const std::string& dir, const engine::RunConfig& config, const engine::RunResult& result);

// Standard error handling of a subcommand: runs `body`, maps InputError and
// std::invalid_argument to exit 2, other failures to 1, printing one line each.
int guarded(const char* command, const std::function<int()>& body);

}  // namespace clogmap::cli
