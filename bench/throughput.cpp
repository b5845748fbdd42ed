// bench/throughput: particle-steps per second of the FLOWING
// 1500-disk hopper on one core, presets fast and paper at phi = 0 and 0.01, and, when `lmp` is
// on the PATH, LAMMPS on the identical state through the export-lammps code path, at the same
// dt and law, with the ratio clogmap/LAMMPS.
//
// Protocol per preset: fill once (fill_only, phi = 0, plug in; cached on disk since fills are
// long), then per row build a fresh simulation of the row's config from that state, remove the
// plug, run W warm-up steps, time K steps (K calibrated to ~--seconds of clogmap time). LAMMPS
// gets the same state (a data file has no contact history, so both start with every
// tangential spring at zero), runs the same W steps, then K timed steps; its time is the
// 'Loop time' of the second run (setup excluded). Rates are per CPU second of the one
// process (LAMMPS: Loop time x its "% CPU use"), as the machine may be shared; the wall-clock
// ratio is printed too. With the default W = 20000 the timed window is the start of the
// discharge (fast: ~2-17 ms after plug removal, paper: ~0.1-3 ms): the pile drains through the
// orifice but no disk has fallen to the removal line yet.
//
//   bench_throughput [--quick] [--rows fast0,fast0.01,paper0,paper0.01[,fast0h]] [--seconds S]
//                    [--steps K] [--warmup W] [--seed N] [--count N] [--no-lammps] [--lmp PATH]
//                    [--cache DIR | --no-cache] [--keep DIR] [--fill-max-overlap R] [--repeats R] [--json]
// A row is <preset><phi>[h]; h: damping.mode=lammps_hertz_history, which LAMMPS runs with
// pair gran/hertz/history (the others run pair granular dmt + mindlin + tsuji, the exact law).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/support.hpp"
#include "config/lammps_export.hpp"
#include "config/run_config_json.hpp"
#include "engine/discharge.hpp"
#include "engine/fill.hpp"
#include "engine/filled_hopper.hpp"
#include "engine/material.hpp"
#include "engine/observe.hpp"
#include "engine/run.hpp"
#include "sweep/hash.hpp"

namespace fs = std::filesystem;
using namespace clogmap;

namespace {

struct Options {
  bool quick = false;
  std::vector<std::string> rows = {"fast0", "fast0.01", "paper0", "paper0.01"};
  double seconds = 8.0;  // target clogmap time per row
  std::int64_t steps = 0, warmup = -1;
  std::uint64_t seed = 1;
  bool lammps = true;
  std::string lmp;
  std::string cache = "/tmp/clogmap_bench_cache";
  std::string keep;
  int count = 1500;
  int repeats = 3;
  bool json = false;  // also one JSON line per row  // timings per row and setup, interleaved, for a spread
  double fill_max_overlap = 0.3;  // max_overlap_ratio of the fill (paper sizes exceed 5% statically)
};

struct Row {
  std::string name, preset;
  double phi;
  bool hertz_history;
};

Row parse_row(const std::string& text) {
  Row r{text, "", 0, false};
  std::string rest;
  for (const char* p : {"fast", "paper"})
    if (text.rfind(p, 0) == 0) {
      r.preset = p;
      rest = text.substr(std::string(p).size());
    }
  if (r.preset.empty()) throw std::invalid_argument("--rows: '" + text + "' must start with fast or paper");
  if (!rest.empty() && rest.back() == 'h') {
    r.hertz_history = true;
    rest.pop_back();
  }
  char* end = nullptr;
  r.phi = std::strtod(rest.c_str(), &end);
  if (rest.empty() || *end != '\0' || r.phi < 0)
    throw std::invalid_argument("--rows: '" + text + "' needs a cohesion phi >= 0 after the preset");
  return r;
}

engine::RunConfig make_config(const Options& o, const std::string& preset, double phi, bool hertz_history,
                              config::json* resolved_out = nullptr) {
  std::vector<std::string> sets = {"preset=" + preset, "particles.count=" + std::to_string(o.count),
                                   "seed=" + std::to_string(o.seed)};
  std::ostringstream phi_text;
  phi_text.precision(17);
  phi_text << phi;
  sets.push_back("material.cohesion_N_per_m=" + phi_text.str());
  if (hertz_history) sets.push_back("damping.mode=lammps_hertz_history");
  const config::json resolved = config::resolve_run_json(config::json::object(), sets);
  if (resolved_out) *resolved_out = resolved;
  return config::to_run_config(resolved);
}

// ---- the filled state, cached -------------------------------------------------------------

struct State {
  std::vector<double> x, y, r, vx, vy, w;
  std::string note;
};

State state_of(const engine::Simulation& sim) {
  const engine::Particles& p = sim.particles();
  const auto copy = [](const engine::HugePageVector<double>& v) { return std::vector<double>(v.begin(), v.end()); };
  return {copy(p.x), copy(p.y), copy(p.radius), copy(p.vx), copy(p.vy), copy(p.omega), ""};
}

// The engine flags "unstable" on NaN or on an overlap above 5% of R_eff. With the paper sizes
// (R_min = 2.5 um) a smallest disk wedged in a force chain under the pile's weight exceeds 5%
// statically (delta ~ (F / (K_n sqrt(R_eff)))^(2/3), ~0.24 um for F ~ 8 uN), so the bench
// records the overlap flag and goes on; only a non-finite state stops it. Both codes integrate
// the same state either way.
std::string g_overlap_flags;
void check_finite(const engine::Simulation& sim, const char* phase) {
  if (!sim.unstable()) return;
  if (sim.instability().rfind("non-finite", 0) == 0)
    throw std::runtime_error(std::string(phase) + " unstable: " + sim.instability());
  if (g_overlap_flags.find(sim.instability()) == std::string::npos)
    g_overlap_flags += std::string(g_overlap_flags.empty() ? "" : "; ") + phase + ": " + sim.instability();
}

// Touching disk-disk contacts per disk: tells a settled pile (~3 in 2D) from a loose one.
double coordination(const engine::Simulation& sim) {
  std::size_t touching = 0;
  sim.for_each_touching_pair([&](std::uint32_t, std::uint32_t, double) { ++touching; });
  return sim.particles().size() ? 2.0 * static_cast<double>(touching) / static_cast<double>(sim.particles().size()) : 0;
}

// fill_only with the run's own protocol. With the paper sizes a smallest disk wedged in a
// force chain exceeds the 5% overlap flag statically, which stops a fill early (seen: 300 of
// 1500 disks in); the bench fills with max_overlap_ratio = --fill-max-overlap (default 0.3:
// model 4's paper fill reached 0.25002 R_eff, which stopped it at 0.25)
// and records the flag like every other. Both codes then integrate the same state.
State fill_state(const engine::RunConfig& run_cfg, double fill_max_overlap, std::string& log) {
  const auto t0 = std::chrono::steady_clock::now();
  engine::RunConfig cfg = run_cfg;
  cfg.max_overlap_ratio = std::max(cfg.max_overlap_ratio, fill_max_overlap);
  engine::FilledHopper filled = engine::fill_only(cfg);
  check_finite(*filled.simulation, "fill");
  if (static_cast<int>(filled.simulation->particles().size()) != cfg.particles.count || !filled.fill.settled)
    throw std::runtime_error("fill ended before the pile settled: " + filled.simulation->instability());
  State s = state_of(*filled.simulation);
  std::ostringstream note;
  note << "fill_only " << filled.fill.time_s << " s (" << filled.fill.steps << " steps, settled="
       << filled.fill.settled << ", packing " << filled.fill.packing_fraction << ", contacts/disk "
       << coordination(*filled.simulation) << ")";
  note << ", " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s wall";
  log = note.str();
  s.note = log;
  return s;
}

State cached_state(const Options& o, const std::string& preset) {
  config::json resolved;
  const engine::RunConfig cfg = make_config(o, preset, 0.0, false, &resolved);
  const std::string key = config::canonical_dump(resolved) + engine::kModelVersion + CLOGMAP_VERSION +
                          " fill_max_overlap=" + std::to_string(o.fill_max_overlap);
  char name[64];
  std::snprintf(name, sizeof name, "fill_%s_%016llx.txt", preset.c_str(),
                static_cast<unsigned long long>(sweep::fnv1a64(key)));
  const std::string path = o.cache.empty() ? "" : o.cache + "/" + name;
  if (!path.empty() && fs::exists(path)) {
    std::ifstream in(path);
    std::string header;
    std::getline(in, header);
    State s;
    double v[6];
    while (in >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5]) {
      s.x.push_back(v[0]), s.y.push_back(v[1]), s.r.push_back(v[2]);
      s.vx.push_back(v[3]), s.vy.push_back(v[4]), s.w.push_back(v[5]);
    }
    if (static_cast<int>(s.x.size()) == o.count) {
      s.note = "cached " + path + " (" + header + ")";
      return s;
    }
  }
  std::fprintf(stderr, "filling %s (%d disks, seed %llu)...\n", preset.c_str(), o.count,
               static_cast<unsigned long long>(o.seed));
  std::string log;
  State s = fill_state(cfg, o.fill_max_overlap, log);
  std::fprintf(stderr, "  %s\n", log.c_str());
  if (!path.empty()) {
    fs::create_directories(o.cache);
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    {
      std::ofstream out(tmp);
      out.precision(17);
      out << log << '\n';
      for (std::size_t i = 0; i < s.x.size(); ++i)
        out << s.x[i] << ' ' << s.y[i] << ' ' << s.r[i] << ' ' << s.vx[i] << ' ' << s.vy[i] << ' ' << s.w[i] << '\n';
    }
    fs::rename(tmp, path);
  }
  return s;
}

// ---- clogmap ---------------------------------------------------------------------------------

// Rates are per CPU second: on a shared machine the wall clock also counts time the process
// waited for a core (LAMMPS prints its own "% CPU use"); wall-clock rates are kept too.
struct Measured {
  std::int64_t steps = 0;
  double seconds = 0, cpu_seconds = 0, particle_steps = 0;
  double pair_fraction = 0;  // LAMMPS: share of the loop in its Pair section
  std::size_t n_start = 0, n_end = 0;
  double rate() const { return cpu_seconds > 0 ? particle_steps / cpu_seconds : 0; }
  double wall_rate() const { return seconds > 0 ? particle_steps / seconds : 0; }
};

// The row's simulation from the state, plug removed, driven by the engine's discharge loop
// (exits logged and removed, samples, stop criteria: what engine::run does per check interval).
struct Flow {
  std::unique_ptr<engine::Simulation> sim;
  std::unique_ptr<engine::DischargeObserver> observer;
  std::unique_ptr<engine::Discharge> discharge;
};

Flow build(const engine::RunConfig& cfg, const engine::Hopper& hopper, const State& s) {
  Flow f;
  f.sim = std::make_unique<engine::Simulation>(engine::hopper_simulation_setup(cfg, hopper));
  for (std::size_t i = 0; i < s.x.size(); ++i) f.sim->add_particle(s.x[i], s.y[i], s.r[i], s.vx[i], s.vy[i], s.w[i]);
  const int n = static_cast<int>(s.x.size());
  const double g = engine::gravity_m_per_s2(cfg);
  f.observer = std::make_unique<engine::DischargeObserver>(hopper, n, g, engine::derive_material(cfg).law,
                                                           cfg.particles.density_kg_m3);
  f.observer->start(*f.sim);
  // The stop criteria run but do not stop the bench: it times a fixed number of steps.
  f.discharge = std::make_unique<engine::Discharge>(
      *f.sim, hopper, *f.observer, engine::DischargeSetup{n, 1.0, 1e300, engine::mean_diameter_m(cfg.particles.diameter), 0,
                                                        cfg.hopper.orifice_m,
                                                        engine::smallest_diameter_m(cfg.particles.diameter)},
      nullptr);
  return f;
}

void advance(Flow& f, std::int64_t steps) {
  const std::int64_t check_every = f.discharge->check_every();
  for (std::int64_t k = 0; k < steps;) {
    const std::int64_t chunk = std::min(check_every, steps - k);
    f.discharge->advance(static_cast<int>(chunk));
    k += chunk;
  }
  check_finite(*f.sim, "flow");
}

Measured time_clogmap(Flow& f, std::int64_t steps) {
  engine::Simulation& sim = *f.sim;
  Measured m;
  m.n_start = sim.particles().size();
  const std::uint64_t ps0 = sim.particle_steps();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  advance(f, steps);
  m.cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.particle_steps = static_cast<double>(sim.particle_steps() - ps0);
  m.steps = steps;
  m.n_end = sim.particles().size();
  return m;
}

// ---- LAMMPS ----------------------------------------------------------------------------------

std::string find_lmp() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (!dir.empty() && ::access((dir + "/lmp").c_str(), X_OK) == 0) return dir + "/lmp";
  return "";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs W + K steps; returns the second run's loop time and its particle-steps, the latter
// integrated from thermo lines every `thermo` steps (LAMMPS drops lost atoms as they leave).
Measured time_lammps(const Options& o, const std::string& dir, const config::LammpsExport& ex, std::int64_t warmup,
                     std::int64_t steps) {
  std::ofstream(dir + "/data.clogmap") << ex.data_file;
  std::ofstream(dir + "/in.clogmap") << ex.input_script;
  const std::int64_t thermo = std::max<std::int64_t>(1, steps / 200);
  std::ofstream(dir + "/in.bench") << "# bench_throughput: in.clogmap runs the warm-up, then the timed run\n"
                                   << "include in.clogmap\n"
                                   << "thermo " << thermo << "\n"
                                   << "run " << steps << "\n";
  const std::string cmd = "cd " + shell_quote(dir) + " && OMP_NUM_THREADS=1 " + shell_quote(o.lmp) +
                          " -in in.bench -var nsteps " + std::to_string(std::max<std::int64_t>(warmup, 1)) +
                          " -log log.lammps -screen none";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("lmp failed: see " + dir + "/log.lammps");
  std::ifstream log(dir + "/log.lammps");
  std::vector<std::string> lines;
  for (std::string line; std::getline(log, line);) lines.push_back(line);
  // The last "Step Time Atoms KinEng" block and the "Loop time" line after it.
  std::size_t header = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].find("Step") != std::string::npos && lines[i].find("Atoms") != std::string::npos) header = i;
  Measured m;
  std::int64_t prev_step = -1;
  double prev_atoms = 0;
  for (std::size_t i = header + 1; i < lines.size(); ++i) {
    if (lines[i].rfind("Loop time of", 0) == 0) {
      int procs = 0;
      long long nsteps = 0;
      if (std::sscanf(lines[i].c_str(), "Loop time of %lf on %d procs for %lld steps", &m.seconds, &procs,
                      &nsteps) != 3 ||
          nsteps != steps)
        throw std::runtime_error("cannot parse '" + lines[i] + "' in " + dir + "/log.lammps");
      m.steps = nsteps;
      // "65.0% CPU use with 1 MPI tasks x 1 OpenMP threads", then the section table.
      double cpu_percent = 100;
      for (std::size_t k = i + 1; k < lines.size() && k < i + 20; ++k) {
        std::sscanf(lines[k].c_str(), "%lf%% CPU use", &cpu_percent);
        double t_min, t_avg;
        if (std::sscanf(lines[k].c_str(), "Pair | %lf | %lf", &t_min, &t_avg) == 2 && m.seconds > 0)
          m.pair_fraction = t_avg / m.seconds;
      }
      m.cpu_seconds = m.seconds * cpu_percent / 100.0;
      break;
    }
    std::istringstream in(lines[i]);
    long long step;
    double time, atoms;
    if (!(in >> step >> time >> atoms)) continue;
    if (prev_step >= 0) m.particle_steps += 0.5 * (prev_atoms + atoms) * static_cast<double>(step - prev_step);
    if (prev_step < 0) m.n_start = static_cast<std::size_t>(atoms);
    m.n_end = static_cast<std::size_t>(atoms);
    prev_step = step;
    prev_atoms = atoms;
  }
  if (m.steps == 0) throw std::runtime_error("no timed run in " + dir + "/log.lammps");
  return m;
}

std::int64_t round2(double v) {  // two significant digits, for steps people can reuse
  if (v < 100) return std::max<std::int64_t>(1, std::llround(v));
  const double p = std::pow(10.0, std::floor(std::log10(v)) - 1);
  return static_cast<std::int64_t>(static_cast<double>(std::llround(v / p)) * p);
}

int run_bench(const Options& o) {
  std::vector<Row> rows;
  for (const auto& r : o.rows) rows.push_back(parse_row(r));
  const bool use_lammps = o.lammps && !o.lmp.empty();
  std::string work = o.keep;
  if (use_lammps && work.empty()) {
    char tmpl[] = "/tmp/clogmap_bench_XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("mkdtemp failed");
    work = tmpl;
  }
  std::printf("# bench_throughput: flowing %d-disk hopper, one core; clogmap %s; %s\n", o.count, CLOGMAP_VERSION,
              use_lammps ? ("LAMMPS " + o.lmp + " (serial, OMP_NUM_THREADS=1), files in " + work).c_str()
                         : "LAMMPS: not run (no lmp on PATH or --no-lammps)");
  std::vector<std::string> notes;
  // Per row: clogmap and the two LAMMPS wall setups, each timed `repeats` times in turn, so that
  // a slow spell of this shared machine hits all three alike.
  struct Line {
    Row row;
    std::size_t n = 0, n_end = 0;
    double dt = 0;
    std::int64_t steps = 0;
    std::vector<double> c, l_int, l_seg;  // ns per particle-step (CPU time)
    double l_pair_int = 0, l_pair_seg = 0;  // ns per particle-step in LAMMPS's Pair section (last repeat)
    std::string style;
  };
  std::vector<Line> out;
  std::string filled_preset;
  State state;
  const std::int64_t warmup = o.warmup >= 0 ? o.warmup : (o.quick ? 2000 : 20000);
  const int repeats = std::max(1, o.repeats);
  for (const Row& row : rows) {
    if (row.preset != filled_preset) {
      state = cached_state(o, row.preset);
      filled_preset = row.preset;
      notes.push_back(row.preset + ": " + state.note);
    }
    const engine::RunConfig cfg = make_config(o, row.preset, row.phi, row.hertz_history);
    const engine::Hopper hopper = engine::make_hopper(cfg.hopper);
    Line line;
    line.row = row;
    std::int64_t steps = o.steps;
    std::int64_t lammps_warmup = warmup;
    for (int k = 0; k < repeats; ++k) {
      Flow flow = build(cfg, hopper, state);
      advance(flow, warmup);
      if (steps <= 0) {  // calibrate K on a short timed stretch (part of the warm-up)
        const Measured probe = time_clogmap(flow, o.quick ? 500 : 2000);
        const double target = o.quick ? 1.0 : o.seconds;
        steps = round2(target * static_cast<double>(probe.steps) / std::max(probe.seconds, 1e-9));
      }
      if (k == 0) lammps_warmup = flow.sim->steps();  // same state at the start of the timed run
      const Measured c = time_clogmap(flow, steps);
      line.n = c.n_start;
      line.n_end = c.n_end;
      line.dt = flow.sim->dt();
      line.c.push_back(1e9 / c.rate());
      std::fprintf(stderr, "%s [%d/%d]: clogmap %.3g particle-steps/s over %lld steps\n", row.name.c_str(), k + 1,
                   repeats, c.rate(), static_cast<long long>(steps));
      if (!use_lammps) continue;
      // The state at the start of the warm-up, exported by the same code path as export-lammps.
      const Flow fresh = build(cfg, hopper, state);
      for (const config::LammpsWalls walls : {config::LammpsWalls::intersect, config::LammpsWalls::per_segment}) {
        const bool per_segment = walls == config::LammpsWalls::per_segment;
        config::LammpsExportOptions eo;
        eo.walls = walls;
        eo.provenance = "bench_throughput row " + row.name + ", seed " + std::to_string(o.seed);
        const config::LammpsExport ex = config::export_lammps(cfg, hopper, fresh.sim->particles(), eo);
        line.style = ex.pair_style;
        const std::string dir = work + "/" + row.name + (per_segment ? "_per_segment" : "_intersect");
        fs::create_directories(dir);
        const Measured l = time_lammps(o, dir, ex, lammps_warmup, steps);
        (per_segment ? line.l_seg : line.l_int).push_back(1e9 / l.rate());
        (per_segment ? line.l_pair_seg : line.l_pair_int) = 1e9 * l.pair_fraction / l.rate();
        std::fprintf(stderr, "%s [%d/%d]: LAMMPS (%s walls) %.3g particle-steps/s\n", row.name.c_str(), k + 1,
                     repeats, per_segment ? "per-segment" : "intersect", l.rate());
      }
    }
    line.steps = steps;
    out.push_back(line);
  }
  for (const auto& n : notes) std::printf("# %s\n", n.c_str());
  if (!g_overlap_flags.empty())
    std::printf("# engine overlap flags (> 5%% of R_eff, not a blow-up; clogmap run would report 'unstable'): %s\n",
                g_overlap_flags.c_str());
  std::printf("# warm-up steps after plug removal: %lld; N = disks at the start of the timed steps "
              "(N_end at its end); %d timings per row and setup\n",
              static_cast<long long>(warmup), repeats);
  std::printf("# ns/ps = ns per particle-step of CPU time, median [min-max] over the timings; LAMMPS walls:\n"
              "# int = one fix on the intersect region, seg = one fix per segment the pile touches;\n"
              "# L_pair = its Pair section alone; ratio = LAMMPS (the faster setup of each timing) / clogmap,\n"
              "# median [min-max] over the timings\n");
  const auto spread = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const double median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f [%.1f-%.1f]", median, v.front(), v.back());
    return std::string(buf);
  };
  std::printf("%-10s %6s %5s %5s %10s %8s %20s", "row", "phi", "N", "N_end", "dt_s", "steps", "clogmap_ns/ps");
  if (use_lammps)
    std::printf(" %20s %7s %20s %7s %20s  %s", "lammps_int_ns/ps", "L_pair", "lammps_seg_ns/ps", "L_pair", "ratio",
                "lammps_pair_style");
  std::printf("\n");
  for (const Line& l : out) {
    std::printf("%-10s %6g %5zu %5zu %10.4g %8lld %20s", l.row.name.c_str(), l.row.phi, l.n, l.n_end, l.dt,
                static_cast<long long>(l.steps), spread(l.c).c_str());
    if (use_lammps) {
      std::vector<double> ratio;
      for (std::size_t k = 0; k < l.c.size(); ++k) ratio.push_back(std::min(l.l_int[k], l.l_seg[k]) / l.c[k]);
      std::printf(" %20s %7.1f %20s %7.1f %20s  %s", spread(l.l_int).c_str(), l.l_pair_int, spread(l.l_seg).c_str(),
                  l.l_pair_seg, spread(ratio).c_str(), l.style.c_str());
    }
    std::printf("\n");
    if (o.json)
      bench::print_json_row("throughput", {{"row", l.row.name}, {"n", l.n}, {"steps", l.steps},
                                           {"clogmap_ns_per_particle_step", l.c},
                                           {"lammps_intersect_ns_per_particle_step", l.l_int},
                                           {"lammps_per_segment_ns_per_particle_step", l.l_seg},
                                           {"lammps_pair_style", l.style}});
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.lmp = find_lmp();
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + ": missing value");
        return argv[++i];
      };
      if (a == "--quick") o.quick = true;
      else if (a == "--rows") {
        o.rows.clear();
        std::stringstream list(value());
        for (std::string r; std::getline(list, r, ',');) o.rows.push_back(r);
      } else if (a == "--seconds") o.seconds = std::stod(value());
      else if (a == "--steps") o.steps = std::stoll(value());
      else if (a == "--warmup") o.warmup = std::stoll(value());
      else if (a == "--seed") o.seed = std::stoull(value());
      else if (a == "--count") o.count = std::stoi(value());
      else if (a == "--fill-max-overlap") o.fill_max_overlap = std::stod(value());
      else if (a == "--no-lammps") o.lammps = false;
      else if (a == "--lmp") o.lmp = value();
      else if (a == "--cache") o.cache = value();
      else if (a == "--no-cache") o.cache.clear();
      else if (a == "--keep") o.keep = value();
      else if (a == "--repeats") o.repeats = std::stoi(value());
      else if (a == "--json") o.json = true;
      else if (a == "-h" || a == "--help") {
        std::printf("usage: bench_throughput [--quick] [--rows fast0,fast0.01,paper0,paper0.01[,fast0h]] "
                    "[--seconds S] [--steps K] [--warmup W] [--seed N] [--count N] [--no-lammps] [--lmp PATH] "
                    "[--cache DIR | --no-cache] [--keep DIR] [--repeats R] [--json]\n");
        return 0;
      } else throw std::invalid_argument("unknown option " + a);
    }
    for (const auto& r : o.rows) parse_row(r);
    return run_bench(o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bench_throughput: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_throughput: failed: %s\n", e.what());
    return 1;
  }
}
