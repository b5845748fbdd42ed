#include "engine/fill.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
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

SimulationSetup hopper_simulation_setup(const RunConfig& config, const Hopper& hopper) {
  SimulationSetup setup = default_simulation_setup(config);
  setup.walls = hopper.walls;
  setup.capacity = static_cast<std::size_t>(config.particles.count);
  return setup;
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

// Places one batch in a band above everything already present.
FillBand insert_batch(Simulation& sim, const Hopper& hopper, const std::vector<double>& radii, Rng& rng) {
  const double r_max = *std::max_element(radii.begin(), radii.end());
  return place_batch(sim, hopper, radii, pile_top(sim.particles(), hopper.y_exit_m) + 2.0 * r_max, rng, false);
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

FillBand place_batch(Simulation& sim, const Hopper& hopper, const std::vector<double>& radii, double band_bottom_m,
                     Rng& rng, bool avoid_present) {
  const double r_max = *std::max_element(radii.begin(), radii.end());
  const double y_lo = band_bottom_m;
  double area = 0;
  for (const double r : radii) area += std::numbers::pi * r * r;
  const double loose_fraction = 0.3;  // sparse enough that random placement succeeds quickly
  double height = std::max(band_height(hopper, y_lo, area / loose_fraction), 2.0 * r_max);
  const double wall_factor = 1.0 / std::cos(hopper.half_angle_rad);  // clearance from a slanted wall

  std::vector<double> px, py;
  px.reserve(radii.size());
  py.reserve(radii.size());
  const Particles& present = sim.particles();
  const std::size_t n_present = present.size();
  // The band grows 1.2x every 200 tries, so a place that exists is found in a few thousand; a
  // disk no place can take (wider than the channel: config checks refuse that) must not spin.
  constexpr int kMaxAttempts = 20000;
  for (const double r : radii) {
    for (int attempt = 0;; ++attempt) {
      if (attempt == kMaxAttempts)
        throw std::runtime_error("fill: no free place above the pile for a disk of diameter " + std::to_string(2 * r) +
                                 " m after " + std::to_string(kMaxAttempts) + " tries (is it wider than the channel?)");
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
      for (std::size_t k = 0; avoid_present && k < n_present && clear; ++k) {
        const double dx = x - present.x[k], dy = y - present.y[k], rs = r + present.radius[k];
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

HopperFill::HopperFill(Simulation& sim, const RunConfig& config, const Hopper& hopper, Rng& rng)
    : sim_(sim),
      hopper_(hopper),
      config_(config),
      rng_(rng),
      n_total_(config.particles.count),
      batch_(std::max(1, static_cast<int>(std::lround(config.fill.batch_fraction * n_total_)))),
      g_(gravity_m_per_s2(config)),
      fall_time_(std::sqrt(2.0 * (hopper.y_top_m - hopper.y_exit_m) / g_)),
      landed_speed_(0.5 * std::sqrt(g_ * mean_diameter_m(config.particles.diameter))),
      t_start_(sim.time()) {
  const int batches = (n_total_ + batch_ - 1) / batch_;
  time_cap_ = config.fill.max_time_s > 0 ? config.fill.max_time_s : (batches + 40) * fall_time_;
  radii_.reserve(static_cast<std::size_t>(batch_));
}

double HopperFill::time_s() const { return sim_.time() - t_start_; }

void HopperFill::record(FillRecord* record) {
  record_ = record;
  record_->fall_time_s = fall_time_;
  record_->landed_speed_m_s = landed_speed_;
  record_->time_cap_s = time_cap_;
}

bool HopperFill::advance() {
  constexpr int kCheckEvery = 50;
  const double t = time_s();
  if (inserted_ < n_total_) {
    const Particles& p = sim_.particles();
    // The next batch goes in once the last one has left its band or landed on the pile.
    bool band_clear = true;
    double batch_speed = 0;
    for (std::size_t i = last_batch_begin_; i < p.size(); ++i) {
      band_clear = band_clear && p.y[i] + p.radius[i] < last_band_bottom_m_;
      batch_speed += std::hypot(p.vx[i], p.vy[i]);
    }
    const std::size_t batch_size = p.size() - last_batch_begin_;
    const bool landed = batch_size > 0 && t - last_insert_time_ >= min_flight_ &&
                        batch_speed / static_cast<double>(batch_size) < landed_speed_;
    if (band_clear || landed || t - last_insert_time_ > fall_time_) {
      radii_.clear();
      for (int k = 0; k < std::min(batch_, n_total_ - inserted_); ++k) {
        radii_.push_back(0.5 * sample_diameter(config_.particles.diameter, rng_));
        diameter_sum_ += 2.0 * radii_.back();
      }
      last_batch_begin_ = p.size();
      const FillBand band = insert_batch(sim_, hopper_, radii_, rng_);
      last_band_bottom_m_ = band.bottom_m;
      last_insert_time_ = t;
      const double r_max = *std::max_element(radii_.begin(), radii_.end());
      min_flight_ = std::sqrt(2.0 * (band.top_m - band.bottom_m + 2.0 * r_max) / g_);
      inserted_ += static_cast<int>(radii_.size());
      if (record_) {
        FillBatch batch;
        batch.band_bottom_m = band.bottom_m;
        batch.min_flight_s = min_flight_;
        batch.time_s = t;
        for (std::size_t i = last_batch_begin_; i < p.size(); ++i) {
          batch.id.push_back(p.id[i]);
          batch.x.push_back(p.x[i]);
          batch.y.push_back(p.y[i]);
          batch.radius.push_back(p.radius[i]);
        }
        record_->batches.push_back(std::move(batch));
        if (inserted_ == n_total_)
          record_->settle_speed_m_s = config_.fill.settle_speed_factor * std::sqrt(g_ * diameter_sum_ / n_total_);
      }
    }
  }
  sim_.step(kCheckEvery);
  steps_ += kCheckEvery;
  if (sim_.unstable()) return false;
  if (inserted_ == n_total_ && time_s() - last_insert_time_ >= min_flight_) {
    const double mean_d = diameter_sum_ / n_total_;
    if (mean_speed(sim_.particles()) < config_.fill.settle_speed_factor * std::sqrt(g_ * mean_d)) {
      settled_ = true;
      return false;
    }
  }
  return time_s() <= time_cap_;
}

FillOutcome HopperFill::outcome() const {
  return {.time_s = time_s(),
          .steps = steps_,
          .settled = settled_,
          .packing_fraction = packing_fraction(sim_.particles(), hopper_)};
}

void HopperFill::save_state(StateWriter& out) const {
  out.put(t_start_);
  out.put(inserted_);
  out.put(last_batch_begin_);
  out.put(last_band_bottom_m_);
  out.put(last_insert_time_);
  out.put(min_flight_);
  out.put(diameter_sum_);
  out.put(steps_);
  out.put(settled_);
}

void HopperFill::load_state(StateReader& in) {
  in.get(t_start_);
  in.get(inserted_);
  in.get(last_batch_begin_);
  in.get(last_band_bottom_m_);
  in.get(last_insert_time_);
  in.get(min_flight_);
  in.get(diameter_sum_);
  in.get(steps_);
  in.get(settled_);
}

FillOutcome fill_hopper(Simulation& sim, const RunConfig& config, const Hopper& hopper, Rng& rng,
                        FillRecord* record) {
  HopperFill fill(sim, config, hopper, rng);
  if (record) fill.record(record);
  while (fill.advance()) {
  }
  return fill.outcome();
}

}  // namespace clogmap::engine
