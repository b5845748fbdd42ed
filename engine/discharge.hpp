// The discharge after plug removal (docs/model.md §4), one loop for run() and the benchmarks:
// step in check intervals, log and remove the disks past the removal line, sample, and stop on
// drained / clogged / timeout / unstable, counting restarts of intermittent flow (and, with
// unclog_taps, tapping each clog open and recording the avalanches between clogs). The stop
// criteria are apart (StopCriteria) so that they can be tested on synthetic exit sequences.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/hopper.hpp"
#include "engine/observe.hpp"
#include "engine/recirculation.hpp"
#include "engine/result.hpp"
#include "engine/simulation.hpp"

namespace clogmap::engine {

// The default time cap after plug removal: 3 T_drain (Beverloo) plus the free fall of the
// pile's top disk to the removal line, so that a small pile whose T_drain is shorter than its
// fall can still drain.
double default_max_time_s(double t_drain_s, double pile_top_m, double removal_line_m, double gravity_m_per_s2);

// The filled pile's mean diameter, its Beverloo drain time and the time cap after plug removal
// (`max_time_s_setting` when > 0, else default_max_time_s), from the disks present.
struct DrainEstimate {
  double mean_diameter_m, t_drain_s, max_time_s;
};
DrainEstimate estimate_drain(const Particles& p, const Hopper& hopper, double orifice_m, double gravity_m_per_s2,
                             double max_time_s_setting);

// Drained / clogged / restarts from the exit times alone, plus the two state tests of the clog
// criterion given by the caller. Times from plug removal.
class StopCriteria {
 public:
  StopCriteria(int n_particles, double t_drain_s);

  // Exit times in order. Counts a restart when the pause before it exceeded tau.
  void on_exit(double time_s);
  // tau = max(0.1 T_drain, 20 mean inter-exit intervals): the pause that counts as a clog.
  double tau_s() const;
  bool drained() const { return exits_ >= drained_count_; }
  // No exit for tau, >= 5% of N still above the exit, and those at rest (mean speed below
  // 0.01 sqrt(g <d>)): the caller says the last two.
  bool clogged(double t, int remaining_above_exit, bool still) const;

  int exits() const { return exits_; }
  int restarts() const { return restarts_; }
  double last_exit_s() const { return last_exit_; }

  // A tap at time_s starts a new avalanche: tau and restarts then look at its exits only, and
  // the pause that makes a clog counts from the tap.
  void start_avalanche(double time_s);
  int avalanche_exits() const { return avalanche_exits_; }
  // The last exit or tap, whichever is later: when the current pause began.
  double quiet_since_s() const { return quiet_since_; }

 private:
  int n_, drained_count_;
  double t_drain_;
  int exits_ = 0, restarts_ = 0, avalanche_exits_ = 0;
  double first_exit_ = 0, last_exit_ = 0, quiet_since_ = 0;
};

struct DischargeSetup {
  int n_particles;         // N of the run
  double t_drain_s;        // Beverloo estimate
  double max_time_s;       // time cap after plug removal
  double mean_diameter_m;  // <d>, for the still-speed of the clog criterion
  int unclog_taps = 0;     // taps allowed after clogs (RunConfig::unclog_taps)
  double orifice_m = 0;    // D, the reach of a tap and the width an arch must cover
  double smallest_diameter_m = 0;  // an open gap this wide across the orifice lets a disk through
  bool recirculate = false;        // put every disk that leaves back at the top (RunConfig::recirculate)
  std::int64_t recirculate_grains = 0;  // with recirculate: stop after this many exits (0: no limit)
  std::uint64_t seed = 0;               // with recirculate: the run's seed, for the placements
};

// The widest stretch of the orifice |x| < D/2 that no disk present covers, whatever its height:
// the disks' shadows on the x axis. An arch spans the channel from wall to wall at some height
// through disks that touch, so its shadow covers the whole orifice; an open gap means there is
// no arch anywhere above the exit.
double widest_open_gap_m(const Particles& particles, double orifice_m);

class Discharge {
 public:
  // Removes the plug; `bond_during_flow` (may be null) collects the Bond numbers sampled in flow.
  Discharge(Simulation& sim, const Hopper& hopper, DischargeObserver& observer, const DischargeSetup& setup,
            BondHistogram* bond_during_flow);
  // Goes on from save_state's bytes (the plug is already out in the simulation's state).
  Discharge(Simulation& sim, const Hopper& hopper, DischargeObserver& observer, const DischargeSetup& setup,
            BondHistogram* bond_during_flow, StateReader& state);

  // One check interval (about 1 us of simulated time, at least one step) or `steps` if given:
  // steps, exits, samples, criteria. Returns false once the run has stopped.
  bool advance(int steps = 0);
  int check_every() const { return check_every_; }

  bool stopped() const { return stopped_; }
  RunStatus status() const { return status_; }  // timeout while running
  double time_s() const;                        // since plug removal
  const StopCriteria& criteria() const { return criteria_; }
  // Particle-steps since plug removal up to the check that saw the last exit (the discharge),
  // and after it (the tail: the wait of the clog criterion, or a timeout's flowless end).
  std::uint64_t discharge_particle_steps() const;
  std::uint64_t tail_particle_steps() const;
  // With taps: the size of every avalanche that ended in a clog, in order (the first counts
  // from plug removal and may be 0), and the taps after which no disk left before the next clog.
  const std::vector<int>& avalanche_sizes() const { return avalanche_sizes_; }
  int failed_taps() const { return failed_taps_; }
  // With recirculate: every avalanche, the last one open unless the run ended at a clog.
  const std::vector<Avalanche>& avalanches() const { return avalanches_; }

  void save_state(StateWriter& out) const;

 private:
  Simulation& sim_;
  DischargeObserver& observer_;
  DischargeSetup setup_;
  BondHistogram* bond_;
  StopCriteria criteria_;
  double t0_, still_speed_;
  int check_every_;
  double sample_interval_s_;
  double next_sample_ = 0;
  std::uint64_t steps_at_start_, steps_at_last_exit_;
  bool stopped_ = false;
  RunStatus status_ = RunStatus::timeout;
  double y_orifice_m_;
  int taps_left_;
  bool tapped_ = false;
  std::vector<int> avalanche_sizes_;
  int failed_taps_ = 0;
  // With recirculate only (a run without it saves the state it always did).
  std::unique_ptr<Recirculation> recirculation_;
  std::vector<Avalanche> avalanches_;

  void tap();
  template <typename Self, typename F>
  static void state_fields(Self& self, F&& field);
};

}  // namespace clogmap::engine
