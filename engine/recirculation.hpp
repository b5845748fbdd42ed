// Recirculation (docs/model.md §4): every disk that leaves through the removal line goes back in
// at the top by the fill's placement rule, the same disk size (so the same mass and the same
// size distribution), so that a hopper of N disks passes any number of grains and its clogs are
// those of a stationary flow. Also what a recirculating run reports differently: the time cap
// for its grain count and the flow rate over its flowing time.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "engine/hopper.hpp"
#include "engine/observe.hpp"
#include "engine/result.hpp"
#include "engine/rng.hpp"
#include "engine/simulation.hpp"
#include "engine/state_io.hpp"

namespace clogmap::engine {

// p0, the chance that an arch forms as the plug opens, is read from the first avalanche: it
// ended in a clog before kArchAtOpeningGrains disks had passed. Exponential avalanche sizes are
// memoryless, so the sizes beyond this count (s - kArchAtOpeningGrains, of the avalanches that
// reach it) have the same mean <s> whatever the count, and the early clogs are p0's alone but
// for the exponential's own share 1 - exp(-kArchAtOpeningGrains / <s>).
inline constexpr std::int64_t kArchAtOpeningGrains = 10;
// true: the first avalanche clogged before the count; false: it passed the count; empty: it
// ended short of the count without a clog (a time cap, a wall-stuck stop), which says nothing.
std::optional<bool> arch_at_opening(const std::vector<Avalanche>& avalanches);

class Recirculation {
 public:
  // `seed`: the run's; the placements draw from a stream of their own, so that the fill's draws
  // stay what they are without recirculation. `pile_top_m`: the highest disk top at plug removal.
  Recirculation(const Hopper& hopper, std::uint64_t seed, double pile_top_m);

  // Puts the disks of exits[from..] back, at rest, in one batch placed by the fill's rule in a
  // band 2 r_max above the pile as it stood at plug removal (not above the highest disk: in
  // flow that is the last disk put back, and a band on top of it would climb without end),
  // clear of every disk present; the observer then tracks them from where they are.
  void reinsert(Simulation& sim, DischargeObserver& observer, const std::vector<ExitEvent>& exits, std::size_t from);

  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 private:
  const Hopper& hopper_;
  Rng rng_;
  double pile_top_m_;
  std::vector<double> radii_;  // scratch
};

// The highest disk top, or y = exit when none: the pile's top at plug removal.
double pile_top_m(const Particles& p, const Hopper& hopper);

// The automatic time cap's room for recirculate_grains exits: 3 T_drain per load of N disks
// beyond the first (the first load's 3 T_drain is in the cap already). 0 without a grain count.
double recirculation_extra_time_s(std::int64_t grains, int n_particles, double t_drain_s);

// The flow rate of a recirculating run, over its flowing time: the middle 50 % of the exits as
// docs/model.md §5 (exits i1 = floor(n/4) to i3 = floor(3n/4)), counting only the intervals
// between two exits of the same avalanche, so that clog pauses and taps are not flow time:
// W = (intervals counted) / (their total duration), the kg/s rate from the masses of the later
// exit of each counted interval. With one avalanche this is the middle-50 % rate exactly.
struct FlowRate {
  std::optional<double> per_s, kg_per_s;
};
FlowRate flowing_flow_rate(const std::vector<ExitEvent>& exits, const std::vector<Avalanche>& avalanches,
                           double density_kg_m3);

}  // namespace clogmap::engine
