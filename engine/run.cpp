#include "engine/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "engine/discharge.hpp"
#include "engine/fill.hpp"
#include "engine/hopper.hpp"
#include "engine/material.hpp"
#include "engine/observe.hpp"
#include "engine/rng.hpp"
#include "engine/simulation.hpp"

namespace clogmap::engine {
namespace {

Snapshot take_snapshot(const Simulation& sim, const char* label) {
  Snapshot s;
  s.label = label;
  s.step = sim.steps();
  s.time_s = sim.time();
  const Particles& p = sim.particles();
  s.particles.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    s.particles.push_back({p.id[i], p.radius[i], p.x[i], p.y[i], p.vx[i], p.vy[i], p.omega[i]});
  return s;
}

// "t_0040.0ms": zero-padded so the files of a movie sort by name in time order.
std::string snapshot_label(double t_s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "t_%06.1fms", t_s * 1e3);
  return buffer;
}

}  // namespace

SimulationSetup hopper_simulation_setup(const RunConfig& config, const Hopper& hopper) {
  SimulationSetup setup = default_simulation_setup(config);
  setup.walls = hopper.walls;
  setup.capacity = static_cast<std::size_t>(config.particles.count);
  return setup;
}

namespace {

void check_runnable(const RunConfig& config) {
  if (config.dt_s > 0 && !config.force_dt && config.dt_s > stable_time_step(config))
    throw std::invalid_argument("dt_s: above the stable bound (set force_dt to run anyway)");
}

// The hopper and its simulation, before the fill.
FilledHopper empty_hopper(const RunConfig& config) {
  check_runnable(config);
  FilledHopper state{make_hopper(config.hopper), nullptr, {}};
  state.simulation = std::make_unique<Simulation>(hopper_simulation_setup(config, state.hopper));
  return state;
}

}  // namespace

FilledHopper fill_only(const RunConfig& config) {
  FilledHopper filled = empty_hopper(config);
  Rng rng(config.seed);
  filled.fill = fill_hopper(*filled.simulation, config, filled.hopper, rng, [](double) {});
  return filled;
}

RunResult run(const RunConfig& config, const RunHooks& hooks) {
  const auto wall_start = std::chrono::steady_clock::now();
  FilledHopper state = empty_hopper(config);
  const Hopper& hopper = state.hopper;
  Simulation& sim = *state.simulation;
  Rng rng(config.seed);
  const double g = config.gravity_G * kStandardGravity;
  const int n = config.particles.count;

  RunResult result;
  result.seed = config.seed;
  result.n_particles = n;
  result.dt_s = sim.dt();

  // Progress and cancellation, both throttled to the simulated-time interval of the hooks.
  double next_progress = 0;
  const char* phase = "fill";
  double phase_limit = 0;
  int discharged = 0;
  auto check = [&](double t) {
    if (hooks.cancel && hooks.cancel->load(std::memory_order_relaxed)) throw RunCancelled{};
    if (hooks.on_progress && t >= next_progress) {
      next_progress = t + hooks.progress_interval_s;
      hooks.on_progress({phase, t, phase_limit, static_cast<int>(sim.particles().size()), discharged,
                         sim.particle_steps()});
    }
  };

  const FillOutcome fill = fill_hopper(sim, config, hopper, rng, check);
  result.fill_time_s = fill.time_s;
  result.fill_steps = fill.steps;
  result.fill_settled = fill.settled;
  result.packing_fraction = fill.packing_fraction;

  DrainEstimate drain = estimate_drain(sim.particles(), hopper, config.hopper.orifice_m, g, config.max_time_s);
  // Each tap adds a clog's wait (tau >= 0.1 T_drain) and a restart to the run: the automatic
  // cap leaves half a T_drain for each.
  if (config.max_time_s <= 0) drain.max_time_s += 0.5 * config.unclog_taps * drain.t_drain_s;
  result.t_drain_estimate_s = drain.t_drain_s;
  result.max_time_s = drain.max_time_s;

  DischargeObserver observer(hopper, n, g, derive_material(config).cohesion_N_per_m, config.particles.density_kg_m3);
  if (hooks.capture_snapshots) result.snapshots.push_back(take_snapshot(sim, "plug_removal"));
  observer.sample_bond(sim, result.bond_at_plug_removal);
  observer.start(sim);
  result.fill_particle_steps = sim.particle_steps();

  if (!sim.unstable()) {
    phase = "discharge";
    phase_limit = result.max_time_s;
    next_progress = 0;
    Discharge discharge(sim, hopper, observer,
                        {n, drain.t_drain_s, drain.max_time_s, drain.mean_diameter_m, config.unclog_taps,
                         config.hopper.orifice_m},
                        &result.bond_during_flow);
    const double snapshot_every = hooks.capture_snapshots ? hooks.snapshot_interval_s : 0.0;
    double next_snapshot = snapshot_every;
    while (discharge.advance()) {
      discharged = discharge.criteria().exits();
      if (snapshot_every > 0 && discharge.time_s() >= next_snapshot) {
        result.snapshots.push_back(take_snapshot(sim, snapshot_label(next_snapshot).c_str()));
        next_snapshot += snapshot_every;
      }
      check(discharge.time_s());
    }
    result.status = discharge.status();
    result.restarts = discharge.criteria().restarts();
    if (result.status == RunStatus::clogged) {
      result.clog_time_s = discharge.criteria().last_exit_s();
      result.avalanche_size = discharge.criteria().exits();
    }
    if (config.unclog_taps > 0) {
      result.avalanche_sizes = discharge.avalanche_sizes();
      result.failed_taps = discharge.failed_taps();
      result.avalanche_size.reset();
      if (!result.avalanche_sizes.empty()) result.avalanche_size = result.avalanche_sizes.front();
    }
    result.sim_time_s = discharge.time_s();
    result.discharge_particle_steps = discharge.discharge_particle_steps();
    result.tail_particle_steps = discharge.tail_particle_steps();
    result.tail_time_s = result.sim_time_s - discharge.criteria().last_exit_s();
  } else {
    result.status = RunStatus::unstable;
  }
  if (result.status == RunStatus::unstable) result.unstable_reason = sim.instability();

  observer.finish(result);
  result.discharged_fraction = static_cast<double>(result.discharged) / n;
  if (hooks.capture_snapshots) result.snapshots.push_back(take_snapshot(sim, "end"));
  result.steps = sim.steps();
  result.particle_steps = sim.particle_steps();
  result.max_overlap_ratio_seen = sim.max_overlap_ratio_seen();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.particle_steps_per_s = result.wall_time_s > 0 ? static_cast<double>(result.particle_steps) / result.wall_time_s : 0;
  return result;
}

}  // namespace clogmap::engine
