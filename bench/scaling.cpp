// bench/scaling: cost per particle-step of the flowing hopper at
// N = 1.5e3, 1.5e4, 1.5e5 in a hopper widened with sqrt(N / 1500) (every length of the default
// hopper scaled, so the pile has the same shape), printed with its ratio to N = 1500.
//
// The pour of 1.5e5 disks would cost hours, so every N gets the same cheaper protocol instead:
// disks (fast preset sizes) on a loose hexagonal lattice in the channel, settled with the plug
// in under 20 G x sqrt(N / 1500) (up to --settle steps), gravity lowered to 1 G over --relax
// steps in a viscous bath, the pile left to come to rest, then the plug removed, --warmup
// steps of discharge and --steps timed steps (CPU time of this thread). The table prints the state at rest and while
// flowing (contacts, speeds, overlaps) next to the cost, so that one can see the same kind of
// state is compared at each N, which is what "linear in N" asks.
//
// --tiles K1,K2,...: a second table, K copies of the N = 1500 pile side by side, each in its
// own hopper: the same local state at every N, which separates the code's scaling from the
// physics of a taller pile (more contacts per disk) in the widened hopper. Its rows are timed
// in --bursts rounds taken in turn (this machine is shared: a slow spell then hits every row).
// --pile FILE keeps the prepared N = 1500 pile, so that two builds are timed on the same one.
// --isa P1,P2,...: each tiled row once per instruction-set path (scalar, avx2, avx512; default
// the environment's, see engine/instruction_set.hpp), timed in the same rounds; at the end the
// states of the rows of one tile count are compared bit for bit.
//
//   bench_scaling [--sizes 1500,15000,150000] [--tiles 1,10,100] [--settle 400000] [--relax 100000]
//                 [--warmup 50000] [--steps 10000] [--bursts 10] [--pile FILE] [--isa avx512]
//                 [--verbose 1]   (progress of the preparation on stderr) [--json] (a JSON line per row)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bench/support.hpp"
#include "config/run_config_json.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/material.hpp"
#include "engine/rng.hpp"
#include "engine/sizes.hpp"

using namespace clogmap;

namespace {

using bench::thread_cpu_s;

// A pile at rest with the plug in, and how it was prepared.
struct Pile {
  engine::Hopper hopper;
  std::unique_ptr<engine::Simulation> sim;
  int settle_steps = 0, relax_steps = 0;
  double rest_mean_speed_m_s = 0, rest_touching_per_particle = 0, rest_overlap_ratio = 0;
};

// The timed discharge.
struct Flow {
  double ns_per_particle_step;
  double pairs_per_particle;
  double steps_per_rebuild;
  double touching_per_particle;
  double max_speed_m_s;
  double max_overlap_ratio;
};

struct Contacts {
  double per_particle, max_overlap_ratio;
};

Contacts contacts(const engine::Simulation& sim) {
  std::size_t touching = 0;
  double max_overlap = 0;
  const engine::Particles& p = sim.particles();
  sim.for_each_touching_pair([&](std::uint32_t i, std::uint32_t j, double r_eff) {
    ++touching;
    max_overlap = std::max(max_overlap, (p.radius[i] + p.radius[j] - std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j])) / r_eff);
  });
  return {static_cast<double>(touching) / static_cast<double>(std::max<std::size_t>(1, p.size())), max_overlap};
}

// `steps` steps; disks past the removal line leave, as in a run (checked every 10 steps, like
// its observer).
void advance(engine::Simulation& sim, double y_removal_m, int steps) {
  for (int s = 0; s < steps;) {
    const int chunk = std::min(10 - static_cast<int>(sim.steps() % 10), steps - s);
    sim.step(chunk);
    s += chunk;
    if (sim.steps() % 10 == 0) {
      const engine::Particles& p = sim.particles();
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.y[i] < y_removal_m) sim.remove_particle(i);
    }
  }
}

// --warmup steps, then --steps timed ones (CPU time of this thread).
Flow flow(engine::Simulation& sim, double y_removal_m, int warmup, int steps) {
  advance(sim, y_removal_m, warmup);
  const std::uint64_t before = sim.particle_steps();
  const int rebuilds_before = sim.rebuilds();
  const double start = thread_cpu_s();
  advance(sim, y_removal_m, steps);
  const double seconds = thread_cpu_s() - start;
  const Contacts c = contacts(sim);
  double vmax = 0;
  const engine::Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) vmax = std::max(vmax, std::hypot(p.vx[i], p.vy[i]));
  return {1e9 * seconds / static_cast<double>(sim.particle_steps() - before),
          static_cast<double>(sim.pair_count()) / static_cast<double>(p.size()),
          static_cast<double>(steps) / std::max(1, sim.rebuilds() - rebuilds_before), c.per_particle, vmax,
          c.max_overlap_ratio};
}

// The default run config and hopper for N disks, every length x sqrt(N / 1500).
std::pair<engine::RunConfig, engine::Hopper> widened(int n) {
  engine::RunConfig config = config::to_run_config(config::resolve_run_json(config::json::object()));
  config.particles.count = n;
  const double scale = std::sqrt(n / 1500.0);
  engine::HopperParams& h = config.hopper;
  h.top_width_m *= scale;
  h.height_m *= scale;
  h.orifice_m *= scale;
  h.throat_length_m *= scale;
  return {config, engine::make_hopper(h)};
}

Pile prepare(int n, int settle, int relax_cap, bool verbose) {
  const auto [config, hopper] = widened(n);
  const double scale = std::sqrt(n / 1500.0);
  // Settle under 20 G x scale: the lattice compacts in about the same number of steps at
  // every N (the time to fall the pile's height goes as sqrt(height / g)). Then gravity is
  // lowered to 1 G geometrically over --relax steps, slowly enough that the squeezed pile
  // unloads without rebounding, and the pile left to come to rest at 1 G (the fill's own
  // criterion, mean speed < 1e-3 sqrt(g <d>), or --relax / 2 more steps): the measured flow
  // starts from a pile at rest under its own weight at every N.
  const double g_run = engine::gravity_m_per_s2(config), g_settle = 20.0 * scale * g_run;
  engine::SimulationSetup setup = engine::hopper_simulation_setup(config, hopper);
  setup.gravity_m_per_s2 = g_settle;
  Pile pile{hopper, std::make_unique<engine::Simulation>(setup)};
  engine::Simulation& sim = *pile.sim;
  engine::Rng rng(1);
  const double spacing = engine::largest_diameter_m(config.particles.diameter) * 1.02;
  const double wall_clearance = 0.5 * spacing / std::cos(hopper.half_angle_rad);
  int placed = 0;
  for (int row = 0; placed < n; ++row) {
    const double y = hopper.y_exit_m + 0.5 * spacing + row * spacing * std::sqrt(3.0) / 2;
    const double half = hopper.half_width_at(y - 0.5 * spacing) - wall_clearance;
    // Sites on one global hexagonal lattice, so that adjacent rows keep their distance.
    const double offset = (row % 2) * 0.5 * spacing;
    const double first = std::ceil((-half - offset) / spacing) * spacing + offset;
    for (double x = first; x <= half && placed < n; x += spacing, ++placed)
      sim.add_particle(x, y, 0.5 * engine::sample_diameter(config.particles.diameter, rng));
  }
  const double d_mean = engine::mean_diameter_m(config.particles.diameter);
  auto report = [&](const char* phase, int step) {
    if (!verbose) return;
    std::size_t touching = 0;
    sim.for_each_touching_pair([&](std::uint32_t, std::uint32_t, double) { ++touching; });
    const engine::Particles& p = sim.particles();
    std::size_t fastest = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::hypot(p.vx[i], p.vy[i]) > std::hypot(p.vx[fastest], p.vy[fastest])) fastest = i;
    std::fprintf(stderr,
                 "N=%d %s step %d: g = %.3g G, mean speed %.3g m/s, touching/N %.3f, top %.4g m; fastest %.3g m/s "
                 "at (%.4g, %.4g) m, R %.3g m%s\n",
                 n, phase, step, sim.gravity() / engine::kStandardGravity, engine::mean_speed(p),
                 static_cast<double>(touching) / n, *std::max_element(p.y.begin(), p.y.end()),
                 std::hypot(p.vx[fastest], p.vy[fastest]), p.x[fastest], p.y[fastest], p.radius[fastest],
                 sim.unstable() ? (" UNSTABLE: " + sim.instability()).c_str() : "");
  };
  int settle_steps = 0;  // settled: mean speed < 1e-2 sqrt(g_settle <d>), checked every 1000 steps
  while (settle_steps < settle && !(settle_steps > 0 && engine::mean_speed(sim.particles()) < 1e-2 * std::sqrt(g_settle * d_mean))) {
    sim.step(1000);
    settle_steps += 1000;
    if (settle_steps % 25000 == 0) report("settle", settle_steps);
  }
  // Unloaded from the settling gravity, a tall pile keeps creeping and ringing for far longer
  // than the bench can afford, so the preparation, and only it, adds a viscous bath: velocities shrink by 0.1 % per step while gravity ramps down and for --relax / 2
  // steps after; then the pile is left alone until it is at rest (or --relax / 2 steps).
  const double rest_speed = config.fill.settle_speed_factor * std::sqrt(g_run * d_mean);
  auto bath = [&] {
    engine::Particles& m = sim.particles_mutable();
    for (std::size_t i = 0; i < m.size(); ++i) {
      m.vx[i] *= 0.999;
      m.vy[i] *= 0.999;
      m.omega[i] *= 0.999;
    }
  };
  int relax_steps = 0;
  for (; relax_steps < relax_cap; ++relax_steps) {
    if (relax_steps % 25000 == 0) report("relax", relax_steps);
    if (relax_steps % 100 == 0) sim.set_gravity(g_settle * std::pow(g_run / g_settle, relax_steps / (double)relax_cap));
    sim.step();
    bath();
  }
  sim.set_gravity(g_run);
  for (; relax_steps < 3 * relax_cap / 2; ++relax_steps) {
    if (relax_steps % 25000 == 0) report("bath", relax_steps);
    sim.step();
    bath();
  }
  for (; relax_steps < 2 * relax_cap; ++relax_steps) {
    if (relax_steps % 25000 == 0) report("rest", relax_steps);
    if (relax_steps % 100 == 0 && engine::mean_speed(sim.particles()) < rest_speed) break;
    sim.step();
  }
  const Contacts rest = contacts(sim);
  pile.settle_steps = settle_steps;
  pile.relax_steps = relax_steps;
  pile.rest_mean_speed_m_s = engine::mean_speed(sim.particles());
  pile.rest_touching_per_particle = rest.per_particle;
  pile.rest_overlap_ratio = rest.max_overlap_ratio;
  return pile;
}

// The N = 1500 pile for the tiled rows, kept in `path` (hex floats: x y radius vx vy omega per
// disk) so that versions of the code are timed on the very same pile: preparing it runs the
// engine, whose arithmetic the versions may change. Prepared and written if `path` is absent.
Pile tile_pile(const std::string& path, int settle, int relax, bool verbose) {
  if (!path.empty()) {
    if (std::FILE* in = std::fopen(path.c_str(), "r")) {
      const auto [config, hopper] = widened(1500);
      Pile pile{hopper, std::make_unique<engine::Simulation>(engine::hopper_simulation_setup(config, hopper))};
      double x, y, r, vx, vy, w;
      while (std::fscanf(in, "%la %la %la %la %la %la", &x, &y, &r, &vx, &vy, &w) == 6) pile.sim->add_particle(x, y, r, vx, vy, w);
      std::fclose(in);
      std::fprintf(stderr, "bench_scaling: tiled pile read from %s (%zu disks)\n", path.c_str(), pile.sim->particles().size());
      return pile;
    }
  }
  Pile pile = prepare(1500, settle, relax, verbose);
  if (!path.empty()) {
    std::FILE* out = std::fopen(path.c_str(), "w");
    if (!out) {
      std::fprintf(stderr, "bench_scaling: cannot write %s\n", path.c_str());
      std::exit(2);
    }
    const engine::Particles& p = pile.sim->particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      std::fprintf(out, "%a %a %a %a %a %a\n", p.x[i], p.y[i], p.radius[i], p.vx[i], p.vy[i], p.omega[i]);
    std::fclose(out);
  }
  return pile;
}

// `tiles` copies of the N = 1500 pile side by side, each in its own hopper (plug out): the same
// local state at every N, so what changes with N is only the code's (memory, grid, sort).
std::unique_ptr<engine::Simulation> tiled(const Pile& pile, int tiles, engine::InstructionSet path) {
  const engine::RunConfig config = config::to_run_config(config::resolve_run_json(config::json::object()));
  const double pitch = pile.hopper.top_width_m + 1e-3;  // 1 mm of wall between neighbours
  engine::SimulationSetup setup = engine::hopper_simulation_setup(config, pile.hopper);
  setup.walls.clear();
  for (int t = 0; t < tiles; ++t)
    for (std::size_t w = 0; w < pile.hopper.walls.size(); ++w) {
      if (static_cast<int>(w) == pile.hopper.plug_index) continue;
      engine::Segment seg = pile.hopper.walls[w];
      seg.ax += t * pitch;
      seg.bx += t * pitch;
      setup.walls.push_back(seg);
    }
  const engine::Particles& q = pile.sim->particles();
  setup.capacity = q.size() * static_cast<std::size_t>(tiles);
  setup.instruction_set = path;
  auto sim = std::make_unique<engine::Simulation>(setup);
  for (int t = 0; t < tiles; ++t)
    for (std::size_t i = 0; i < q.size(); ++i)
      sim->add_particle(q.x[i] + t * pitch, q.y[i], q.radius[i], q.vx[i], q.vy[i], q.omega[i]);
  return sim;
}

// The tiled rows are timed in `bursts` rounds, each row `steps / bursts` steps per round in
// turn, so that a slow spell of this shared machine hits every row alike; the table gives the
// cost over all rounds and in the fastest round (the machine's quiet figure).
struct TiledRow {
  int tiles;
  engine::InstructionSet path;
  std::unique_ptr<engine::Simulation> sim;
  std::uint64_t particle_steps = 0;
  int rebuilds = 0;
  double seconds = 0, best_ns = 1e300;
};

void print_tiled(const Pile& pile, const std::vector<long long>& tiles, const std::vector<engine::InstructionSet>& paths,
                 int warmup, int steps, int bursts, bool json) {
  const double y_removal = pile.hopper.y_removal_m;
  std::vector<TiledRow> rows;
  for (const long long t : tiles)
    for (const engine::InstructionSet k : paths) {
      rows.push_back({static_cast<int>(t), k, tiled(pile, static_cast<int>(t), k)});
      advance(*rows.back().sim, y_removal, warmup);
    }
  const int per_burst = std::max(1, steps / std::max(1, bursts));
  for (int b = 0; b < bursts; ++b)
    for (TiledRow& row : rows) {
      const std::uint64_t before = row.sim->particle_steps();
      const int rebuilds_before = row.sim->rebuilds();
      const double start = thread_cpu_s();
      advance(*row.sim, y_removal, per_burst);
      const double seconds = thread_cpu_s() - start;
      const std::uint64_t done = row.sim->particle_steps() - before;
      row.particle_steps += done;
      row.rebuilds += row.sim->rebuilds() - rebuilds_before;
      row.seconds += seconds;
      row.best_ns = std::min(row.best_ns, 1e9 * seconds / static_cast<double>(done));
    }
  std::printf("Tiled: copies of the N = 1500 pile at rest, side by side, plugs out (%d rounds of %d steps):\n", bursts,
              per_burst);
  std::printf("%7s %7s %6s | %8s %10s %8s %8s | %9s %8s %10s | %9s %8s\n", "tiles", "N", "path", "pairs/N",
              "touching/N", "steps/", "v_max", "ns/part.", "vs", "ns/contact", "fastest", "vs");
  std::printf("%7s %7s %6s | %8s %10s %8s %8s | %9s %8s %10s | %9s %8s\n", "", "", "", "", "", "rebuild", "[m/s]",
              "-step", "first", "-step", "round", "first");
  const double first = 1e9 * rows.front().seconds / static_cast<double>(rows.front().particle_steps);
  const double first_best = rows.front().best_ns;
  for (const TiledRow& row : rows) {
    const engine::Simulation& sim = *row.sim;
    const Contacts c = contacts(sim);
    double vmax = 0;
    const engine::Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) vmax = std::max(vmax, std::hypot(p.vx[i], p.vy[i]));
    const double ns = 1e9 * row.seconds / static_cast<double>(row.particle_steps);
    const std::string path = engine::to_string(row.path);
    std::printf("%7d %7zu %6s | %8.2f %10.2f %8.0f %8.3f | %9.2f %8.2f %10.2f | %9.2f %8.2f\n", row.tiles,
                pile.sim->particles().size() * row.tiles, path.c_str(),
                static_cast<double>(sim.pair_count()) / static_cast<double>(p.size()), c.per_particle,
                static_cast<double>(per_burst * bursts) / std::max(1, row.rebuilds), vmax, ns, ns / first,
                ns / c.per_particle, row.best_ns, row.best_ns / first_best);
    if (json)
      bench::print_json_row("scaling_tiled", {{"tiles", row.tiles},
                                              {"n", pile.sim->particles().size() * row.tiles},
                                              {"path", engine::to_string(row.path)},
                                              {"ns_per_particle_step", ns},
                                              {"vs_first", ns / first},
                                              {"fastest_round_ns", row.best_ns},
                                              {"touching_per_disk", c.per_particle},
                                              {"state_fingerprint", bench::hex(bench::state_fingerprint(p))}});
  }
  // Rows of one tile count differ only in the instruction-set path, which must not change a bit.
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (std::size_t b = a + 1; b < rows.size(); ++b) {
      if (rows[a].tiles != rows[b].tiles) continue;
      const engine::Particles& p = rows[a].sim->particles();
      const engine::Particles& q = rows[b].sim->particles();
      bool same = p.size() == q.size() && rows[a].sim->steps() == rows[b].sim->steps();
      for (std::size_t i = 0; same && i < p.size(); ++i)
        same = p.id[i] == q.id[i] && p.x[i] == q.x[i] && p.y[i] == q.y[i] && p.vx[i] == q.vx[i] &&
               p.vy[i] == q.vy[i] && p.omega[i] == q.omega[i];
      std::printf("%d tiles, path %s vs %s: states after %lld steps %s (%zu disks left)\n", rows[a].tiles,
                  engine::to_string(rows[a].path), engine::to_string(rows[b].path),
                  static_cast<long long>(rows[a].sim->steps()), same ? "bit-identical" : "DIFFER", p.size());
    }
}

}  // namespace

int main(int argc, char** argv) {
  bench::Options o(argc, argv,
                   "bench_scaling [--sizes 1500,15000,150000] [--tiles K,...] [--settle S] [--relax R] [--warmup W] "
                   "[--steps K] [--bursts B] [--pile FILE] [--isa scalar,avx2,avx512] [--verbose 1] [--json]");
  const std::vector<long long> sizes = o.integers("--sizes", {1500, 15000, 150000}), tiles = o.integers("--tiles", {});
  const int settle = static_cast<int>(o.integer("--settle", 400000)), relax = static_cast<int>(o.integer("--relax", 100000));
  const int warmup = static_cast<int>(o.integer("--warmup", 50000)), steps = static_cast<int>(o.integer("--steps", 10000));
  const int bursts = static_cast<int>(o.integer("--bursts", 10));
  const bool verbose = o.integer("--verbose", 0) != 0;
  const std::string pile_path = o.text("--pile", "");
  std::vector<engine::InstructionSet> paths;
  for (const std::string& name : o.list("--isa", {engine::to_string(engine::instruction_set_from_environment())})) {
    bool known = false;
    for (const engine::InstructionSet set : engine::available_instruction_sets())
      if (name == engine::to_string(set)) paths.push_back(set), known = true;
    if (!known) bench::Options::fail("--isa: '" + name + "' is not a path this CPU runs (scalar, avx2, avx512)");
  }
  o.check_all_used();
  const engine::RunConfig defaults = config::to_run_config(config::resolve_run_json(config::json::object()));
  const double rest_speed_unit = defaults.fill.settle_speed_factor *
                                 std::sqrt(engine::gravity_m_per_s2(defaults) * engine::mean_diameter_m(defaults.particles.diameter));
  if (!sizes.empty()) {
    std::printf("Widened hopper (every length x sqrt(N / 1500)):\n");
    std::printf("%7s | %15s %10s %10s %12s | %8s %10s %8s %8s %10s %9s %8s %10s\n", "", "at rest:", "", "", "",
                "flowing:", "", "", "", "", "", "", "");
    std::printf("%7s | %15s %10s %10s %12s | %8s %10s %8s %8s %10s %9s %8s %10s\n", "N", "settle+relax", "v_mean/",
                "touch/N", "overlap/Reff", "pairs/N", "touching/N", "steps/", "v_max", "overlap/", "ns/part.", "vs",
                "ns/contact");
    std::printf("%7s | %15s %10s %10s %12s | %8s %10s %8s %8s %10s %9s %8s %10s\n", "", "steps", "rest", "", "", "",
                "", "rebuild", "[m/s]", "Reff", "-step", "first", "-step");
  }
  double first = 0;
  for (const long long size : sizes) {
    const int n = static_cast<int>(size);
    Pile pile = prepare(n, settle, relax, verbose);
    pile.sim->set_wall_active(static_cast<std::size_t>(pile.hopper.plug_index), false);
    const Flow f = flow(*pile.sim, pile.hopper.y_removal_m, warmup, steps);
    if (first == 0) first = f.ns_per_particle_step;
    std::printf("%7d | %7d+%-7d %10.2f %10.2f %12.4f | %8.2f %10.2f %8.0f %8.3f %10.4f %9.2f %8.2f %10.2f\n", n,
                pile.settle_steps, pile.relax_steps, pile.rest_mean_speed_m_s / rest_speed_unit,
                pile.rest_touching_per_particle, pile.rest_overlap_ratio, f.pairs_per_particle,
                f.touching_per_particle, f.steps_per_rebuild, f.max_speed_m_s, f.max_overlap_ratio,
                f.ns_per_particle_step, f.ns_per_particle_step / first, f.ns_per_particle_step / f.touching_per_particle);
    std::fflush(stdout);
    if (o.json())
      bench::print_json_row("scaling_widened", {{"n", n},
                                                {"ns_per_particle_step", f.ns_per_particle_step},
                                                {"vs_first", f.ns_per_particle_step / first},
                                                {"touching_per_disk", f.touching_per_particle},
                                                {"pairs_per_disk", f.pairs_per_particle}});
  }
  if (!tiles.empty())
    print_tiled(tile_pile(pile_path, settle, relax, verbose), tiles, paths, warmup, steps, bursts, o.json());
  return 0;
}
