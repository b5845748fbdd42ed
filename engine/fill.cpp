#include "engine/fill.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "engine/material.hpp"
#include "engine/sizes.hpp"

namespace clogmap::engine {

double mean_speed(const Particles& p) {
  if (p.size() == 0) return 0.0;
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) sum += std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
  return sum / static_cast<double>(p.size());
}

namespace {

double pile_top(const Particles& p, double floor_y) {
  double top = floor_y;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.radius[i]);
  return top;
}

// Height above y_lo of the channel (throat, cone, reservoir as they come) holding `area`.
double band_height(const Hopper& hopper, double y_lo, double area) {
  const double target = hopper.area_below(y_lo) + area;
  double lo = y_lo, hi = y_lo + 1e-3 * (hopper.y_top_m - hopper.y_exit_m);
  while (hopper.area_below(hi) < target) hi = y_lo + 2.0 * (hi - y_lo);
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (hopper.area_below(mid) < target ? lo : hi) = mid;
  }
  return hi - y_lo;
}

struct Band {
  double bottom_m, top_m;
};

// Places one batch in a band above everything already present.
Band insert_batch(Simulation& sim, const Hopper& hopper, const std::vector<double>& radii, Rng& rng) {
  const double r_max = *std::max_element(radii.begin(), radii.end());
  const double y_lo = pile_top(sim.particles(), hopper.y_exit_m) + 2.0 * r_max;
  double area = 0;
  for (const double r : radii) area += std::numbers::pi * r * r;
  const double loose_fraction = 0.3;  // sparse enough that random placement succeeds quickly
  double height = std::max(band_height(hopper, y_lo, area / loose_fraction), 2.0 * r_max);
  const double wall_factor = 1.0 / std::cos(hopper.half_angle_rad);  // clearance from a slanted wall

  std::vector<double> px, py;
  px.reserve(radii.size());
  py.reserve(radii.size());
  for (const double r : radii) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 200 == 0) height *= 1.2;  // crowded: grow the band upward
      const double y = rng.uniform(y_lo + r, y_lo + height - r > y_lo + r ? y_lo + height - r : y_lo + r);
      const double half = hopper.half_width_at(y - r) - r * wall_factor;
      if (half <= 0) continue;
      const double x = rng.uniform(-half, half);
      bool clear = true;
      for (std::size_t k = 0; k < px.size() && clear; ++k) {
        const double dx = x - px[k], dy = y - py[k], rs = r + radii[k];
        clear = dx * dx + dy * dy >= rs * rs;
      }
      if (!clear) continue;
      px.push_back(x);
      py.push_back(y);
      sim.add_particle(x, y, r);
      break;
    }
  }
  return {y_lo, y_lo + height};
}

double packing_fraction(const Particles& p, const Hopper& hopper) {
  const double top = pile_top(p, hopper.y_exit_m);
  const double cut = hopper.y_exit_m + 0.5 * (top - hopper.y_exit_m);
  double disks = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.y[i] < cut && p.y[i] > hopper.y_exit_m) disks += std::numbers::pi * p.radius[i] * p.radius[i];
  const double channel = hopper.area_below(cut);
  return channel > 0 ? disks / channel : 0.0;
}

}  // namespace

FillOutcome fill_hopper(Simulation& sim, const RunConfig& config, const Hopper& hopper, Rng& rng,
                        const std::function<void(double)>& check) {
  const int n_total = config.particles.count;
  const int batch = std::max(1, static_cast<int>(std::lround(config.fill.batch_fraction * n_total)));
  const double g = config.gravity_G * kStandardGravity;
  const double fall_time = std::sqrt(2.0 * (hopper.y_top_m - hopper.y_exit_m) / g);
  const int batches = (n_total + batch - 1) / batch;
  const double time_cap = config.fill.max_time_s > 0 ? config.fill.max_time_s : (batches + 40) * fall_time;
  const int check_every = 50;
  const double landed_speed = 0.5 * std::sqrt(g * mean_diameter_m(config.particles.diameter));

  const double t_start = sim.time();
  std::vector<double> radii;
  radii.reserve(static_cast<std::size_t>(batch));
  int inserted = 0;
  std::size_t last_batch_begin = 0;
  Band last_band{0, 0};
  double last_insert_time = -1e300;
  // A batch starts at rest: before it has had the time to fall through its band onto the
  // pile, a low speed means it has not started falling, not that it has landed.
  double min_flight = 0;
  double diameter_sum = 0;
  FillOutcome out;
  while (true) {
    const double t = sim.time() - t_start;
    if (inserted < n_total) {
      const Particles& p = sim.particles();
      // The next batch goes in once the last one has left its band or landed on the pile.
      bool band_clear = true;
      double batch_speed = 0;
      for (std::size_t i = last_batch_begin; i < p.size(); ++i) {
        band_clear = band_clear && p.y[i] + p.radius[i] < last_band.bottom_m;
        batch_speed += std::hypot(p.vx[i], p.vy[i]);
      }
      const std::size_t batch_size = p.size() - last_batch_begin;
      const bool landed = batch_size > 0 && t - last_insert_time >= min_flight &&
                          batch_speed / static_cast<double>(batch_size) < landed_speed;
      if (band_clear || landed || t - last_insert_time > fall_time) {
        radii.clear();
        for (int k = 0; k < std::min(batch, n_total - inserted); ++k) {
          radii.push_back(0.5 * sample_diameter(config.particles.diameter, rng));
          diameter_sum += 2.0 * radii.back();
        }
        last_batch_begin = p.size();
        last_band = insert_batch(sim, hopper, radii, rng);
        last_insert_time = t;
        const double r_max = *std::max_element(radii.begin(), radii.end());
        min_flight = std::sqrt(2.0 * (last_band.top_m - last_band.bottom_m + 2.0 * r_max) / g);
        inserted += static_cast<int>(radii.size());
      }
    }
    sim.step(check_every);
    out.steps += check_every;
    check(sim.time() - t_start);
    if (sim.unstable()) break;
    if (inserted == n_total && sim.time() - t_start - last_insert_time >= min_flight) {
      const double mean_d = diameter_sum / n_total;
      if (mean_speed(sim.particles()) < config.fill.settle_speed_factor * std::sqrt(g * mean_d)) {
        out.settled = true;
        break;
      }
    }
    if (sim.time() - t_start > time_cap) break;
  }
  out.time_s = sim.time() - t_start;
  out.packing_fraction = packing_fraction(sim.particles(), hopper);
  return out;
}

}  // namespace clogmap::engine
