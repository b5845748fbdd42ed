#include "engine/observe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/material.hpp"

namespace clogmap::engine {
namespace {
constexpr int kSpeedBins = 100;
constexpr int kVyBins = 4000;
}  // namespace

DischargeObserver::DischargeObserver(const Hopper& hopper, int n, double g, const ContactLaw& law, double density)
    : hopper_(hopper), gravity_(g), law_(law), density_(density) {
  last_y_.assign(static_cast<std::size_t>(n), 1e300);
  exits_.reserve(static_cast<std::size_t>(n));
  exit_mass_.reserve(static_cast<std::size_t>(n));
  crossings_.reserve(4 * static_cast<std::size_t>(n));
  bond_sum_.assign(static_cast<std::size_t>(n), 0.0);
  touching_.assign(static_cast<std::size_t>(n), 0);
  // No disk above the exit moves faster than free fall from the top of the hopper.
  speed_hist_max_ = 1.5 * std::sqrt(2.0 * g * (hopper.y_top_m - hopper.y_exit_m));
  speed_hist_.assign(kSpeedBins, 0);
  vy_hist_.assign(kVyBins, 0);
}

void DischargeObserver::save_state(StateWriter& out) const {
  out.put(last_y_);
  out.put(exits_);
  out.put(exit_mass_);
  out.put(crossings_);
  out.put(speed_hist_);
  out.put(vy_hist_);
  out.put(speed_sum_);
  out.put(speed_sq_sum_);
  out.put(speed_samples_);
}

void DischargeObserver::load_state(StateReader& in) {
  const std::size_t n = last_y_.size();
  in.get(last_y_);
  in.get(exits_);
  in.get(exit_mass_);
  in.get(crossings_);
  in.get(speed_hist_);
  in.get(vy_hist_);
  in.get(speed_sum_);
  in.get(speed_sq_sum_);
  in.get(speed_samples_);
  // Recirculation adds disks with new ids: the table only grows.
  if (last_y_.size() < n || speed_hist_.size() != kSpeedBins || vy_hist_.size() != kVyBins)
    throw std::runtime_error("run state: another run's observer");
}

void DischargeObserver::start(const Simulation& sim) {
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) last_y_[p.id[i]] = p.y[i];
}

void DischargeObserver::track_added(const Simulation& sim, std::size_t first) {
  const Particles& p = sim.particles();
  for (std::size_t i = first; i < p.size(); ++i) {
    if (p.id[i] >= last_y_.size()) last_y_.resize(static_cast<std::size_t>(p.id[i]) + 1, 1e300);
    last_y_[p.id[i]] = p.y[i];
  }
  // Until the next step removes the disks that left, both are present.
  if (p.size() > bond_sum_.size()) {
    bond_sum_.resize(p.size(), 0.0);
    touching_.resize(p.size(), 0);
  }
}

int DischargeObserver::check(Simulation& sim, double t) {
  const Particles& p = sim.particles();
  int new_exits = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double& last = last_y_[p.id[i]];
    if (last >= hopper_.y_mid_throat_m && p.y[i] < hopper_.y_mid_throat_m)
      crossings_.push_back({t, p.x[i], -p.vy[i]});
    last = p.y[i];
    if (p.y[i] < hopper_.y_removal_m) {  // gone at the next step's list rebuild
      exits_.push_back({t, p.x[i], p.vx[i], p.vy[i], p.radius[i]});
      exit_mass_.push_back(p.mass[i]);
      sim.remove_particle(i);
      ++new_exits;
    }
  }
  return new_exits;
}

int DischargeObserver::remaining_above_exit(const Simulation& sim) const {
  const Particles& p = sim.particles();
  return static_cast<int>(std::count_if(p.y.begin(), p.y.end(), [&](double y) { return y > hopper_.y_exit_m; }));
}

double DischargeObserver::mean_speed_above_exit(const Simulation& sim) const {
  const Particles& p = sim.particles();
  double sum = 0;
  int count = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.y[i] > hopper_.y_exit_m) {
      sum += std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
      ++count;
    }
  return count ? sum / count : 0.0;
}

void DischargeObserver::sample_speeds(const Simulation& sim) {
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] <= hopper_.y_exit_m) continue;
    const double speed = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    speed_sum_ += speed;
    speed_sq_sum_ += speed * speed;
    ++speed_samples_;
    const int b = static_cast<int>(speed / speed_hist_max_ * kSpeedBins);
    ++speed_hist_[static_cast<std::size_t>(std::clamp(b, 0, kSpeedBins - 1))];
    const int v = static_cast<int>((p.vy[i] / speed_hist_max_ + 1.0) * 0.5 * kVyBins);
    ++vy_hist_[static_cast<std::size_t>(std::clamp(v, 0, kVyBins - 1))];
  }
}

void DischargeObserver::sample_bond(const Simulation& sim, BondHistogram& into) {
  const Particles& p = sim.particles();
  std::fill(bond_sum_.begin(), bond_sum_.begin() + static_cast<std::ptrdiff_t>(p.size()), 0.0);
  std::fill(touching_.begin(), touching_.begin() + static_cast<std::ptrdiff_t>(p.size()), 0);
  // Bo_i = sum_j F_c(R_eff) / (m_i g), F_c linear in R_eff: the R_eff are summed, the law's
  // bond_number applies the rest.
  sim.for_each_touching_pair([&](std::uint32_t i, std::uint32_t j, double r_eff) {
    bond_sum_[i] += r_eff;
    bond_sum_[j] += r_eff;
    touching_[i] = touching_[j] = 1;
  });
  const double neck_top = hopper_.y_orifice_m + 2.0 * hopper_.orifice_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!touching_[i] || p.y[i] < hopper_.y_exit_m || p.y[i] > neck_top) continue;
    into.add(bond_number(law_, bond_sum_[i], p.radius[i], density_, gravity_));
  }
}

namespace {

// Value at cumulative fraction q of an equal-bin histogram over [lo, hi).
double histogram_quantile(const std::vector<std::uint64_t>& h, double lo, double hi, double q) {
  std::uint64_t total = 0;
  for (const auto c : h) total += c;
  if (total == 0) return 0.0;
  const double target = q * static_cast<double>(total);
  double cumulative = 0;
  const double width = (hi - lo) / static_cast<double>(h.size());
  for (std::size_t b = 0; b < h.size(); ++b) {
    const double next = cumulative + static_cast<double>(h[b]);
    if (next >= target && h[b] > 0)
      return lo + width * (static_cast<double>(b) + (target - cumulative) / static_cast<double>(h[b]));
    cumulative = next;
  }
  return hi;
}

}  // namespace

void DischargeObserver::finish(RunResult& result) const {
  SpeedStats& s = result.speed;
  s.samples = speed_samples_;
  if (speed_samples_ > 0) {
    const double n = static_cast<double>(speed_samples_);
    s.mean_m_per_s = speed_sum_ / n;
    s.std_m_per_s = std::sqrt(std::max(0.0, speed_sq_sum_ / n - s.mean_m_per_s * s.mean_m_per_s));
    s.vy_p5_m_per_s = histogram_quantile(vy_hist_, -speed_hist_max_, speed_hist_max_, 0.05);
    s.vy_p95_m_per_s = histogram_quantile(vy_hist_, -speed_hist_max_, speed_hist_max_, 0.95);
  }
  s.histogram_max_m_per_s = speed_hist_max_;
  s.histogram = speed_hist_;

  result.exits = exits_;
  result.discharged = static_cast<int>(exits_.size());
  const std::size_t n = exits_.size();
  if (n >= 4) {
    const std::size_t i1 = n / 4, i3 = (3 * n) / 4;
    const double span = exits_[i3].time_s - exits_[i1].time_s;
    if (span > 0) {
      result.flow_rate_per_s = static_cast<double>(i3 - i1) / span;
      double mass = 0;
      for (std::size_t k = i1 + 1; k <= i3; ++k) mass += exit_mass_[k];
      result.flow_rate_kg_per_s = mass / span;
    }
  }

  ThroatProfile& tp = result.throat_profile;
  const double d = hopper_.orifice_m;
  for (int b = 0; b < ThroatProfile::kBins; ++b) tp.x_m[b] = -0.5 * d + (b + 0.5) * d / ThroatProfile::kBins;
  if (n >= 2) {
    const ThroatProfile::Window window = ThroatProfile::window(exits_.front().time_s, exits_.back().time_s);
    std::array<double, ThroatProfile::kBins> sum{};
    for (const Crossing& c : crossings_) {
      if (c.time_s < window.from_s || c.time_s > window.to_s) continue;
      const int b = std::clamp(static_cast<int>((c.x_m / d + 0.5) * ThroatProfile::kBins), 0, ThroatProfile::kBins - 1);
      sum[b] += c.speed_m_per_s;
      ++tp.count[b];
    }
    for (int b = 0; b < ThroatProfile::kBins; ++b)
      if (tp.count[b] > 0) {
        tp.v_m_per_s[b] = sum[b] / static_cast<double>(tp.count[b]);
        tp.peak_m_per_s = std::max(tp.peak_m_per_s.value_or(-1e300), *tp.v_m_per_s[b]);
      }
    // v(0): the two central bins; v(|x| = 0.4 D): the bins centred at +-0.35 D and +-0.45 D.
    auto mean_of = [&](std::initializer_list<int> bins) -> std::optional<double> {
      double total = 0;
      for (const int b : bins) {
        if (!tp.v_m_per_s[b]) return std::nullopt;
        total += *tp.v_m_per_s[b];
      }
      return total / static_cast<double>(bins.size());
    };
    const auto centre = mean_of({4, 5}), edge = mean_of({0, 1, 8, 9});
    if (centre && edge && *centre > 0) tp.flatness = *edge / *centre;
  }
}

}  // namespace clogmap::engine
