// Observers of the discharge (docs/model.md §5): exit log, mid-throat crossings for the velocity
// profile, speed samples, granular Bond numbers. Buffers are sized up front; no allocation
// per step.
#pragma once

#include <vector>

#include "engine/hopper.hpp"
#include "engine/contact.hpp"
#include "engine/result.hpp"
#include "engine/simulation.hpp"

namespace clogmap::engine {

struct Crossing {
  double time_s, x_m, speed_m_per_s;  // downward speed -v_y
};

class DischargeObserver {
 public:
  // `law`: the disk-disk contact law, whose pull-off force the Bond numbers weigh.
  DischargeObserver(const Hopper& hopper, int n_particles, double gravity_m_per_s2, const ContactLaw& law,
                    double density_kg_m3);

  // At plug removal: remember where every disk is, so only later crossings count.
  void start(const Simulation& sim);
  // Every few steps: logs and removes disks past the removal line, records mid-throat
  // crossings. Returns the number of new exits.
  int check(Simulation& sim, double t);
  // Disks added since plug removal (recirculation puts the ones that left back), from index
  // `first` on: tracked from where they are now, so only their later crossings count.
  void track_added(const Simulation& sim, std::size_t first);
  // Every 2 ms: speeds of the disks above the exit, Bond numbers in the neck.
  void sample_speeds(const Simulation& sim);
  void sample_bond(const Simulation& sim, BondHistogram& into);

  int remaining_above_exit(const Simulation& sim) const;
  double mean_speed_above_exit(const Simulation& sim) const;

  const std::vector<ExitEvent>& exits() const { return exits_; }
  void finish(RunResult& result) const;  // speed stats, throat profile, flow rate

  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 private:
  const Hopper& hopper_;
  double gravity_;
  ContactLaw law_;
  double density_;
  std::vector<double> last_y_;  // by particle id
  std::vector<ExitEvent> exits_;
  std::vector<double> exit_mass_;
  std::vector<Crossing> crossings_;
  std::vector<double> bond_sum_;  // scratch, by index
  std::vector<std::uint8_t> touching_;
  // Speed statistics over all samples.
  double speed_hist_max_;
  std::vector<std::uint64_t> speed_hist_;
  std::vector<std::uint64_t> vy_hist_;  // fine bins over [-max, max) for percentiles
  double speed_sum_ = 0, speed_sq_sum_ = 0;
  std::uint64_t speed_samples_ = 0;
};

}  // namespace clogmap::engine
