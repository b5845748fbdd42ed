#include "sweep/cost.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/beverloo.hpp"
#include "engine/material.hpp"
#include "engine/recirculation.hpp"

namespace clogmap::sweep {

CostEstimate estimate_cost(const engine::RunConfig& config) {
  const double g = engine::gravity_m_per_s2(config);
  const double n = config.particles.count;
  const double d_mean = engine::mean_diameter_m(config.particles.diameter);
  const double area = 0.25 * std::numbers::pi * d_mean * d_mean;
  const double t_drain = n / engine::beverloo_rate_per_s(g, config.hopper.orifice_m, d_mean, area);
  const double t_fill = 0.7 * t_drain + 1.5 * std::sqrt(2.0 * config.hopper.height_m / g);
  const double dt = config.dt_s > 0 ? config.dt_s : engine::auto_time_step(config);
  const double seconds_per_simulated_s = 0.65 * n / dt * kSecondsPerParticleStep;
  double cap = config.max_time_s > 0 ? config.max_time_s : 3.0 * t_drain;
  double discharge = 0.5 * t_drain;
  if (config.recirculate) {
    // It passes its grain count at about the drain rate, or runs to its cap.
    if (config.max_time_s <= 0)
      cap += engine::recirculation_extra_time_s(config.recirculate_grains, config.particles.count, t_drain);
    discharge = config.recirculate_grains > 0 ? std::min(cap, t_drain * config.recirculate_grains / n) : cap;
  }
  return {seconds_per_simulated_s * (t_fill + discharge), seconds_per_simulated_s * (t_fill + cap)};
}

std::string core_hours_text(double seconds) {
  const double hours = std::max(0.0, seconds) / 3600.0;
  char text[48];
  std::snprintf(text, sizeof text, hours >= 10 ? "%.0f core-hours" : "%.2g core-hours", hours);
  return text;
}

std::string wall_time_text(double seconds) {
  const double s = std::max(0.0, seconds);
  char text[48];
  if (s < 90)
    std::snprintf(text, sizeof text, "%.0f s", s);
  else if (s < 90 * 60)
    std::snprintf(text, sizeof text, "%.0f min", s / 60);
  else if (s < 48 * 3600)
    std::snprintf(text, sizeof text, "%.1f h", s / 3600);
  else if (s < 1000 * 86400.0)
    std::snprintf(text, sizeof text, s < 10 * 86400 ? "%.1f days" : "%.0f days", s / 86400);
  else
    std::snprintf(text, sizeof text, "%.0f years", s / (365.25 * 86400));
  return text;
}

std::string confirmation_reason(double total_s, double longest_run_s) {
  std::string reason;
  if (total_s > kConfirmTotal_s)
    reason = core_hours_text(total_s) + " in all, more than a core-week (" + core_hours_text(kConfirmTotal_s) + ")";
  if (longest_run_s > kConfirmRun_s)
    reason += (reason.empty() ? "" : ", and ") + std::string("one run is expected to take ") +
              wall_time_text(longest_run_s) + " of one core, more than a day";
  return reason;
}

}  // namespace clogmap::sweep
