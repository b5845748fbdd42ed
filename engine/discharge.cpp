#include "engine/discharge.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "engine/beverloo.hpp"

namespace clogmap::engine {

double default_max_time_s(double t_drain_s, double pile_top_m, double removal_line_m, double gravity_m_per_s2) {
  return 3.0 * t_drain_s + std::sqrt(2.0 * std::max(pile_top_m - removal_line_m, 0.0) / gravity_m_per_s2);
}

DrainEstimate estimate_drain(const Particles& p, const Hopper& hopper, double orifice_m, double gravity_m_per_s2,
                             double max_time_s_setting) {
  const double n = static_cast<double>(p.size());
  double diameter_sum = 0, area_sum = 0, pile_top = hopper.y_exit_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    diameter_sum += 2 * p.radius[i];
    area_sum += std::numbers::pi * p.radius[i] * p.radius[i];
    pile_top = std::max(pile_top, p.y[i] + p.radius[i]);
  }
  DrainEstimate e;
  e.mean_diameter_m = diameter_sum / n;
  e.t_drain_s = n / beverloo_rate_per_s(gravity_m_per_s2, orifice_m, e.mean_diameter_m, area_sum / n);
  e.max_time_s = max_time_s_setting > 0
                     ? max_time_s_setting
                     : default_max_time_s(e.t_drain_s, pile_top, hopper.y_removal_m, gravity_m_per_s2);
  return e;
}

StopCriteria::StopCriteria(int n_particles, double t_drain_s)
    : n_(n_particles), drained_count_((19 * n_particles + 19) / 20), t_drain_(t_drain_s) {}

namespace {
double tau_for(double t_drain_s, double mean_interval_s) { return std::max(0.1 * t_drain_s, 20.0 * mean_interval_s); }
}  // namespace

void StopCriteria::on_exit(double time_s) {
  if (avalanche_exits_ > 0) {
    // The mean interval including the pause that ends now: a pause long against the flow so far.
    const double mean_interval = (time_s - first_exit_) / static_cast<double>(avalanche_exits_);
    if (time_s - last_exit_ > tau_for(t_drain_, mean_interval)) ++restarts_;
  } else {
    first_exit_ = time_s;
  }
  last_exit_ = quiet_since_ = time_s;
  ++exits_;
  ++avalanche_exits_;
}

void StopCriteria::start_avalanche(double time_s) {
  avalanche_exits_ = 0;
  quiet_since_ = time_s;
}

double StopCriteria::tau_s() const {
  return tau_for(t_drain_, avalanche_exits_ >= 2 ? (last_exit_ - first_exit_) / (avalanche_exits_ - 1) : 0.0);
}

bool StopCriteria::clogged(double t, int remaining_above_exit, bool still) const {
  return t - quiet_since_ >= tau_s() && remaining_above_exit * 20 >= n_ && still;
}

namespace {
// The protocol's cadences in the model's own time sqrt(<d>/g) (docs/model.md §8), so that a run
// scaled by (g, phi, E) -> k (g, phi, E) checks and samples at the same steps. At 1 G with the
// fast preset's <d> = 0.2 mm, sqrt(<d>/g) = 4.5 ms: exits checked every 0.9 us, speeds
// sampled every 2.3 ms.
constexpr double kCheckInterval = 2e-4;  // exit and stop checks [sqrt(<d>/g)], at least every step
constexpr double kSampleInterval = 0.5;  // speed and Bond-number samples [sqrt(<d>/g)]

double free_fall_time(const Simulation& sim, const DischargeSetup& setup) {
  return std::sqrt(setup.mean_diameter_m / sim.gravity());
}

int check_every_steps(const Simulation& sim, const DischargeSetup& setup) {
  return std::max(1, static_cast<int>(kCheckInterval * free_fall_time(sim, setup) / sim.dt()));
}

// Field by field, so that no padding byte of the struct reaches the state.
void put_avalanches(StateWriter& out, const std::vector<Avalanche>& avalanches) {
  out.put(static_cast<std::uint64_t>(avalanches.size()));
  for (const Avalanche& a : avalanches) {
    out.put(a.start_s);
    out.put(a.last_exit_s);
    out.put(a.end_s);
    out.put(a.size);
    out.put(a.clogged);
  }
}

void get_avalanches(StateReader& in, std::vector<Avalanche>& avalanches) {
  std::uint64_t n = 0;
  in.get(n);
  avalanches.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    Avalanche a;
    in.get(a.start_s);
    in.get(a.last_exit_s);
    in.get(a.end_s);
    in.get(a.size);
    in.get(a.clogged);
    avalanches.push_back(a);
  }
}
}  // namespace

Discharge::Discharge(Simulation& sim, const Hopper& hopper, DischargeObserver& observer, const DischargeSetup& setup,
                     BondHistogram* bond_during_flow)
    : sim_(sim),
      observer_(observer),
      setup_(setup),
      bond_(bond_during_flow),
      criteria_(setup.n_particles, setup.t_drain_s),
      t0_(sim.time()),
      still_speed_(0.01 * std::sqrt(sim.gravity() * setup.mean_diameter_m)),
      check_every_(check_every_steps(sim, setup)),
      sample_interval_s_(kSampleInterval * free_fall_time(sim, setup)),
      steps_at_start_(sim.particle_steps()),
      steps_at_last_exit_(sim.particle_steps()),
      y_orifice_m_(hopper.y_orifice_m),
      taps_left_(setup.unclog_taps) {
  sim_.set_wall_active(static_cast<std::size_t>(hopper.plug_index), false);
  if (setup_.recirculate) {
    recirculation_ = std::make_unique<Recirculation>(hopper, setup_.seed, pile_top_m(sim_.particles(), hopper));
    avalanches_.push_back({});  // the first, from plug removal
  }
}

Discharge::Discharge(Simulation& sim, const Hopper& hopper, DischargeObserver& observer, const DischargeSetup& setup,
                     BondHistogram* bond_during_flow, StateReader& state)
    : sim_(sim),
      observer_(observer),
      setup_(setup),
      bond_(bond_during_flow),
      criteria_(setup.n_particles, setup.t_drain_s),
      t0_(0),
      still_speed_(0.01 * std::sqrt(sim.gravity() * setup.mean_diameter_m)),
      check_every_(check_every_steps(sim, setup)),
      sample_interval_s_(kSampleInterval * free_fall_time(sim, setup)),
      steps_at_start_(0),
      steps_at_last_exit_(0),
      y_orifice_m_(hopper.y_orifice_m),
      taps_left_(setup.unclog_taps) {
  state_fields(*this, [&](auto& value) { state.get(value); });
  if (setup_.recirculate) {
    recirculation_ = std::make_unique<Recirculation>(hopper, setup_.seed, 0.0);
    recirculation_->load_state(state);
    get_avalanches(state, avalanches_);
  }
}

template <typename Self, typename F>
void Discharge::state_fields(Self& s, F&& field) {
  field(s.criteria_);
  field(s.t0_);
  field(s.next_sample_);
  field(s.steps_at_start_);
  field(s.steps_at_last_exit_);
  field(s.stopped_);
  field(s.status_);
  field(s.taps_left_);
  field(s.tapped_);
  field(s.avalanche_sizes_);
  field(s.failed_taps_);
}

void Discharge::save_state(StateWriter& out) const {
  state_fields(*this, [&](const auto& value) { out.put(value); });
  // Only a recirculating run has more to save: every other run's state is the bytes it was
  // before recirculation existed (kStateMagic unchanged, their checkpoints still resume), and
  // no build before it could have written a recirculating run's state.
  if (recirculation_) {
    recirculation_->save_state(out);
    put_avalanches(out, avalanches_);
  }
}

double Discharge::time_s() const { return sim_.time() - t0_; }

// Breaks the arch the way a tap on the silo does: every disk within 2 D of the orifice centre
// gets an upward speed sqrt(2 g <d>) (enough to rise one mean diameter) added, deterministically.
void Discharge::tap() {
  Particles& p = sim_.particles_mutable();
  const double reach = 2.0 * setup_.orifice_m;
  const double kick = std::sqrt(2.0 * sim_.gravity() * setup_.mean_diameter_m);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dy = p.y[i] - y_orifice_m_;
    if (p.x[i] * p.x[i] + dy * dy < reach * reach) p.vy[i] += kick;
  }
  tapped_ = true;
}

double widest_open_gap_m(const Particles& p, double orifice_m) {
  const double half = 0.5 * orifice_m;
  std::vector<std::pair<double, double>> shadows;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double lo = std::max(p.x[i] - p.radius[i], -half), hi = std::min(p.x[i] + p.radius[i], half);
    if (lo < hi) shadows.emplace_back(lo, hi);
  }
  std::sort(shadows.begin(), shadows.end());
  double widest = 0, covered_to = -half;
  for (const auto& [lo, hi] : shadows) {
    widest = std::max(widest, lo - covered_to);
    covered_to = std::max(covered_to, hi);
  }
  return std::max(widest, half - covered_to);
}

std::uint64_t Discharge::discharge_particle_steps() const { return steps_at_last_exit_ - steps_at_start_; }
std::uint64_t Discharge::tail_particle_steps() const { return sim_.particle_steps() - steps_at_last_exit_; }

bool Discharge::advance(int steps) {
  sim_.step(steps > 0 ? steps : check_every_);
  const double t = time_s();
  auto stop = [&](RunStatus status) {
    if (!stopped_) {
      status_ = status;
      if (!avalanches_.empty()) avalanches_.back().end_s = t;
    }
    stopped_ = true;
    return false;
  };
  if (sim_.unstable()) return stop(RunStatus::unstable);
  const std::size_t before = observer_.exits().size();
  if (observer_.check(sim_, t) > 0) {
    const auto& exits = observer_.exits();
    for (std::size_t k = before; k < exits.size(); ++k) criteria_.on_exit(exits[k].time_s);
    steps_at_last_exit_ = sim_.particle_steps();
    if (!avalanches_.empty()) {
      avalanches_.back().size = criteria_.avalanche_exits();
      avalanches_.back().last_exit_s = criteria_.last_exit_s();
    }
  }
  if (t >= next_sample_) {
    next_sample_ += sample_interval_s_;
    observer_.sample_speeds(sim_);
    if (bond_) observer_.sample_bond(sim_, *bond_);
  }
  // Recirculating, the hopper never empties: the grain count takes the place of drained.
  if (recirculation_) {
    if (setup_.recirculate_grains > 0 && criteria_.exits() >= setup_.recirculate_grains)
      return stop(RunStatus::drained);
  } else if (criteria_.drained()) {
    return stop(RunStatus::drained);
  }
  if (t - criteria_.quiet_since_s() >= criteria_.tau_s()) {
    const bool still = observer_.mean_speed_above_exit(sim_) < still_speed_;
    // Stopped with the orifice open: what is left clings to the walls, and no tap would help.
    if (still && widest_open_gap_m(sim_.particles(), setup_.orifice_m) >= setup_.smallest_diameter_m)
      return stop(RunStatus::wall_stuck);
    if (criteria_.clogged(t, observer_.remaining_above_exit(sim_), still)) {
      if (setup_.unclog_taps > 0) {
        // The avalanche that just ended: from plug removal (may be 0) or from a tap that freed disks.
        if (!tapped_ || criteria_.avalanche_exits() > 0)
          avalanche_sizes_.push_back(criteria_.avalanche_exits());
        else
          ++failed_taps_;
      }
      if (!avalanches_.empty()) {
        avalanches_.back().clogged = true;
        avalanches_.back().end_s = t;
      }
      if (taps_left_ == 0) return stop(RunStatus::clogged);
      --taps_left_;
      tap();
      criteria_.start_avalanche(t);
      if (recirculation_) avalanches_.push_back({.start_s = t, .end_s = t});
    }
  }
  if (t >= setup_.max_time_s) return stop(RunStatus::timeout);
  if (recirculation_) recirculation_->reinsert(sim_, observer_, observer_.exits(), before);
  return !stopped_;
}

}  // namespace clogmap::engine
