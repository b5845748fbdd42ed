#include "engine/recirculation.hpp"

#include <algorithm>
#include <cstddef>

#include "engine/fill.hpp"
#include "engine/hash.hpp"
#include "engine/material.hpp"

namespace clogmap::engine {

namespace {
// Keeps the placement stream apart from the run's own (which seeds the fill).
constexpr std::uint64_t kStreamTweak = 0x7265636972633031ULL;
}  // namespace

Recirculation::Recirculation(const Hopper& hopper, std::uint64_t seed, double pile_top_m)
    : hopper_(hopper), rng_(splitmix64(seed ^ kStreamTweak)), pile_top_m_(pile_top_m) {}

void Recirculation::reinsert(Simulation& sim, DischargeObserver& observer, const std::vector<ExitEvent>& exits,
                             std::size_t from) {
  if (from >= exits.size()) return;
  radii_.clear();
  for (std::size_t k = from; k < exits.size(); ++k) radii_.push_back(exits[k].radius_m);
  const double r_max = *std::max_element(radii_.begin(), radii_.end());
  const std::size_t first_new = sim.particles().size();
  place_batch(sim, hopper_, radii_, pile_top_m_ + 2.0 * r_max, rng_, true);
  observer.track_added(sim, first_new);
}

void Recirculation::save_state(StateWriter& out) const {
  out.put(rng_);
  out.put(pile_top_m_);
}

void Recirculation::load_state(StateReader& in) {
  in.get(rng_);
  in.get(pile_top_m_);
}

std::optional<bool> arch_at_opening(const std::vector<Avalanche>& avalanches) {
  if (avalanches.empty()) return std::nullopt;
  const Avalanche& first = avalanches.front();
  if (first.size >= kArchAtOpeningGrains) return false;
  if (first.clogged) return true;
  return std::nullopt;
}

double pile_top_m(const Particles& p, const Hopper& hopper) {
  double top = hopper.y_exit_m;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.y[i] + p.radius[i]);
  return top;
}

double recirculation_extra_time_s(std::int64_t grains, int n_particles, double t_drain_s) {
  if (grains <= n_particles) return 0.0;
  return 3.0 * t_drain_s * (static_cast<double>(grains) / n_particles - 1.0);
}

FlowRate flowing_flow_rate(const std::vector<ExitEvent>& exits, const std::vector<Avalanche>& avalanches,
                           double density_kg_m3) {
  const std::size_t n = exits.size();
  FlowRate rate;
  if (n < 4) return rate;
  // avalanche_of[j]: which avalanche exit j belongs to (the avalanches' sizes in order).
  std::vector<std::size_t> avalanche_of(n, avalanches.empty() ? 0 : avalanches.size() - 1);
  std::size_t j = 0;
  for (std::size_t a = 0; a < avalanches.size() && j < n; ++a)
    for (std::int64_t k = 0; k < avalanches[a].size && j < n; ++k) avalanche_of[j++] = a;
  const std::size_t i1 = n / 4, i3 = (3 * n) / 4;
  double span = 0, mass = 0;
  std::size_t intervals = 0;
  for (std::size_t k = i1 + 1; k <= i3; ++k) {
    if (avalanche_of[k] != avalanche_of[k - 1]) continue;
    span += exits[k].time_s - exits[k - 1].time_s;
    mass += sphere_mass(exits[k].radius_m, density_kg_m3);
    ++intervals;
  }
  if (span > 0) {
    rate.per_s = static_cast<double>(intervals) / span;
    rate.kg_per_s = mass / span;
  }
  return rate;
}

}  // namespace clogmap::engine
