#include "engine/run.hpp"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/beverloo.hpp"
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

  double diameter_sum = 0, area_sum = 0;
  for (const double r : sim.particles().radius) {
    diameter_sum += 2 * r;
    area_sum += std::numbers::pi * r * r;
  }
  const double mean_d = diameter_sum / n;
  const double t_drain = n / beverloo_rate_per_s(g, config.hopper.orifice_m, mean_d, area_sum / n);
  result.t_drain_estimate_s = t_drain;
  result.max_time_s = config.max_time_s > 0 ? config.max_time_s : 3.0 * t_drain;

  DischargeObserver observer(hopper, n, g, derive_material(config).cohesion_N_per_m, config.particles.density_kg_m3);
  if (hooks.capture_snapshots) result.snapshots.push_back(take_snapshot(sim, "plug_removal"));
  observer.sample_bond(sim, result.bond_at_plug_removal);
  observer.start(sim);

  if (!sim.unstable()) {
    sim.set_wall_active(static_cast<std::size_t>(hopper.plug_index), false);
    phase = "discharge";
    phase_limit = result.max_time_s;
    next_progress = 0;
    const double t0 = sim.time();
    // Observers every ~1 us of simulated time (>= 1 step); samples every 2 ms.
    const int check_every = std::max(1, static_cast<int>(1e-6 / sim.dt()));
    const double sample_interval = 2e-3;
    double next_sample = 0;
    const int drained_count = (19 * n + 19) / 20;  // >= 95% of N
    const double still_speed = 0.01 * std::sqrt(g * mean_d);
    // Pause that counts as a clog (and, when flow resumes after it, as a restart): physics.md §4.
    auto tau_for = [&](double mean_interval) { return std::max(0.1 * t_drain, 20.0 * mean_interval); };
    double last_exit = 0, first_exit = -1;
    result.status = RunStatus::timeout;
    while (true) {
      sim.step(check_every);
      const double t = sim.time() - t0;
      if (sim.unstable()) {
        result.status = RunStatus::unstable;
        break;
      }
      const std::size_t before = observer.exits().size();
      if (observer.check(sim, t) > 0) {
        const auto& exits = observer.exits();
        for (std::size_t k = before; k < exits.size(); ++k) {
          const double mean_interval = exits.size() >= 2 && first_exit >= 0
                                           ? (exits[k].time_s - first_exit) / static_cast<double>(k)
                                           : 0.0;
          if (k > 0 && exits[k].time_s - last_exit > tau_for(mean_interval)) ++result.restarts;
          if (first_exit < 0) first_exit = exits[k].time_s;
          last_exit = exits[k].time_s;
        }
        discharged = static_cast<int>(exits.size());
      }
      if (t >= next_sample) {
        next_sample += sample_interval;
        observer.sample_speeds(sim);
        observer.sample_bond(sim, result.bond_during_flow);
      }
      if (discharged >= drained_count) {
        result.status = RunStatus::drained;
        break;
      }
      const double mean_interval = discharged >= 2 ? (last_exit - first_exit) / (discharged - 1) : 0.0;
      if (t - last_exit >= tau_for(mean_interval) && observer.remaining_above_exit(sim) * 20 >= n &&
          observer.mean_speed_above_exit(sim) < still_speed) {
        result.status = RunStatus::clogged;
        result.clog_time_s = last_exit;
        result.avalanche_size = discharged;
        break;
      }
      if (t >= result.max_time_s) break;
      check(t);
    }
    result.sim_time_s = sim.time() - t0;
  } else {
    result.status = RunStatus::unstable;
  }
  if (result.status == RunStatus::unstable) result.unstable_reason = sim.instability();

  observer.finish(result);
  result.discharged_fraction = static_cast<double>(result.discharged) / n;
  if (hooks.capture_snapshots) result.snapshots.push_back(take_snapshot(sim, "end"));
  result.steps = sim.steps();
  result.particle_steps = sim.particle_steps();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.particle_steps_per_s = result.wall_time_s > 0 ? static_cast<double>(result.particle_steps) / result.wall_time_s : 0;
  return result;
}

}  // namespace clogmap::engine
