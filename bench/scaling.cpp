// bench/scaling (issue 4 item 4): cost per particle-step of the flowing hopper at
// N = 1.5e3, 1.5e4, 1.5e5 in a hopper widened with sqrt(N / 1500) (every length of the default
// hopper scaled, so the pile has the same shape), printed with its ratio to N = 1500.
//
// The pour of 1.5e5 disks would cost hours, so every N gets the same cheap protocol instead:
// disks (fast preset sizes) on a loose hexagonal lattice in the channel, settled with the plug
// in for --settle steps under 20 G x sqrt(N / 1500) (the lattice compacts alike at every N),
// carried over to 1 G, then the plug removed, --warmup steps, and --steps timed steps
// (CPU time of this thread). What is compared is the per-particle cost of the same kind of
// state at each N, which is what "linear in N" asks.
//
//   bench_scaling [--sizes 1500,15000,150000] [--settle 60000] [--warmup 2000] [--steps 20000]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "config/run_config_json.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/material.hpp"
#include "engine/rng.hpp"
#include "engine/sizes.hpp"

using namespace clogmap;

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Row {
  int n;
  double ns_per_particle_step;
  std::size_t pairs;
  double steps_per_rebuild;
};

Row measure(int n, int settle, int warmup, int steps) {
  engine::RunConfig config = config::to_run_config(config::resolve_run_json(config::json::object()));
  config.particles.count = n;
  const double scale = std::sqrt(n / 1500.0);
  engine::HopperParams& h = config.hopper;
  h.top_width_m *= scale;
  h.height_m *= scale;
  h.orifice_m *= scale;
  h.throat_length_m *= scale;
  const engine::Hopper hopper = engine::make_hopper(h);
  // Settle under 20 G x scale: the lattice compacts in the same number of steps at every N
  // (the time to fall the pile's height goes as sqrt(height / g)). Then carry positions and
  // velocities over to the 1 G simulation that is measured.
  engine::SimulationSetup settle_setup = engine::hopper_simulation_setup(config, hopper);
  settle_setup.gravity_m_per_s2 *= 20.0 * scale;
  engine::Simulation settling(settle_setup);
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
      settling.add_particle(x, y, 0.5 * engine::sample_diameter(config.particles.diameter, rng));
  }
  for (int s = 0; s < settle; ++s) settling.step();
  engine::Simulation sim(engine::hopper_simulation_setup(config, hopper));
  const engine::Particles& q = settling.particles();
  for (std::size_t i = 0; i < q.size(); ++i) sim.add_particle(q.x[i], q.y[i], q.radius[i], q.vx[i], q.vy[i], q.omega[i]);
  sim.set_wall_active(static_cast<std::size_t>(hopper.plug_index), false);
  for (int s = 0; s < warmup; ++s) sim.step();  // nothing reaches the removal line this early
  // Disks past the removal line leave, as in a run (checked every 10 steps, like its observer).
  auto drain = [&] {
    const engine::Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.y[i] < hopper.y_removal_m) sim.remove_particle(i);
  };
  const std::uint64_t before = sim.particle_steps();
  const int rebuilds_before = sim.rebuilds();
  const double start = cpu_seconds();
  for (int s = 0; s < steps; ++s) {
    sim.step();
    if (s % 10 == 9) drain();
  }
  const double seconds = cpu_seconds() - start;
  return {n, 1e9 * seconds / static_cast<double>(sim.particle_steps() - before), sim.pair_count(),
          static_cast<double>(steps) / std::max(1, sim.rebuilds() - rebuilds_before)};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {1500, 15000, 150000};
  int settle = 60000, warmup = 2000, steps = 20000;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string flag = argv[a], value = argv[a + 1];
    if (flag == "--sizes") {
      sizes.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');) sizes.push_back(std::stoi(item));
    } else if (flag == "--settle") {
      settle = std::stoi(value);
    } else if (flag == "--warmup") {
      warmup = std::stoi(value);
    } else if (flag == "--steps") {
      steps = std::stoi(value);
    } else {
      std::fprintf(stderr, "bench_scaling: unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  std::printf("%9s %10s %14s %16s %10s\n", "N", "pairs/N", "steps/rebuild", "ns/particle-step", "vs first");
  double first = 0;
  for (const int n : sizes) {
    const Row r = measure(n, settle, warmup, steps);
    if (first == 0) first = r.ns_per_particle_step;
    std::printf("%9d %10.2f %14.0f %16.2f %10.2f\n", r.n, static_cast<double>(r.pairs) / r.n, r.steps_per_rebuild,
                r.ns_per_particle_step, r.ns_per_particle_step / first);
    std::fflush(stdout);
  }
  return 0;
}
