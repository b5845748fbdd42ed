#include "sweep/cost.hpp"

#include <cmath>
#include <numbers>

#include "engine/beverloo.hpp"
#include "engine/material.hpp"

namespace clogmap::sweep {

CostEstimate estimate_cost(const engine::RunConfig& config) {
  const double g = config.gravity_G * engine::kStandardGravity;
  const double n = config.particles.count;
  const double d_mean = engine::mean_diameter_m(config.particles.diameter);
  const double area = 0.25 * std::numbers::pi * d_mean * d_mean;
  const double t_drain = n / engine::beverloo_rate_per_s(g, config.hopper.orifice_m, d_mean, area);
  const double t_fill = 0.7 * t_drain + 1.5 * std::sqrt(2.0 * config.hopper.height_m / g);
  const double dt = config.dt_s > 0 ? config.dt_s : engine::auto_time_step(config);
  const double seconds_per_simulated_s = 0.65 * n / dt * kSecondsPerParticleStep;
  const double cap = config.max_time_s > 0 ? config.max_time_s : 3.0 * t_drain;
  return {seconds_per_simulated_s * (t_fill + 0.5 * t_drain), seconds_per_simulated_s * (t_fill + cap)};
}

}  // namespace clogmap::sweep
