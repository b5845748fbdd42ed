// Pour-and-settle fill with the plug closed (docs/model.md §4): batches of random-size disks at
// random non-overlapping positions just above the pile, settled under the run's own g and
// phi until all N are in and the mean speed < factor * sqrt(g <d>).
#pragma once

#include "engine/config.hpp"
#include "engine/hopper.hpp"
#include "engine/rng.hpp"
#include <vector>

#include "engine/simulation.hpp"

namespace clogmap::engine {

struct FillOutcome {
  double time_s = 0;
  std::int64_t steps = 0;
  bool settled = false;
  double packing_fraction = 0;  // disk area / channel area in the lower half of the pile
};

double mean_speed(const Particles& p);

// The simulation of a hopper run: its walls, derived material, dt, skin and capacity.
SimulationSetup hopper_simulation_setup(const RunConfig& config, const Hopper& hopper);

// Where a batch went in: its band, from bottom to top.
struct FillBand {
  double bottom_m, top_m;
};

// The fill's placement rule (docs/model.md §4, fill step 2) from a given band bottom: each disk
// at rest at a uniform random height in a band that holds the disks' area at packing 0.3 (at
// least 2 r_max high), at a uniform random x within the channel's half-width at y - R less
// R / cos(alpha/2), rejected if it overlaps a disk placed before it (of the batch, and with
// `avoid_present` every disk already present too); the band grows 1.2x every 200 rejections.
FillBand place_batch(Simulation& sim, const Hopper& hopper, const std::vector<double>& radii, double band_bottom_m,
                     Rng& rng, bool avoid_present);

// One batch as the fill put it in: its disks (ids, places, radii) at rest where they were
// placed, its band's bottom, the time it needs to fall through the band (the landing test waits
// that long) and when it went in (since the fill began).
struct FillBatch {
  std::vector<std::uint32_t> id;
  std::vector<double> x, y, radius;
  double band_bottom_m = 0, min_flight_s = 0, time_s = 0;
};

// What another code needs to pour the same batches by the same rules (export-lammps --fill
// lammps): the batches, T_fall, the landing and settle speeds and the time cap.
struct FillRecord {
  std::vector<FillBatch> batches;
  double fall_time_s = 0, landed_speed_m_s = 0, settle_speed_m_s = 0, time_cap_s = 0;
};

// The fill as a process that advances a few steps at a time, so that a run can stop between
// two advances and go on later (save_state / load_state) with the same bits.
class HopperFill {
 public:
  HopperFill(Simulation& sim, const RunConfig& config, const Hopper& hopper, Rng& rng);

  // Inserts the next batch when the last has landed, steps, and tests the end criteria.
  // Returns false once the fill has ended (settled, time cap or instability).
  bool advance();
  double time_s() const;  // since the fill began
  FillOutcome outcome() const;  // once advance() has returned false
  // Keeps the rules and every batch put in from now on in `record` (the settle speed once the
  // last batch is in).
  void record(FillRecord* record);

  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);

 private:
  Simulation& sim_;
  const Hopper& hopper_;
  const RunConfig& config_;
  Rng& rng_;
  int n_total_, batch_;
  double g_, fall_time_, time_cap_, landed_speed_;
  // The process's state.
  double t_start_;
  int inserted_ = 0;
  std::size_t last_batch_begin_ = 0;
  double last_band_bottom_m_ = 0;  // where the last batch was placed
  double last_insert_time_ = -1e300;
  // A batch starts at rest: before it has had the time to fall through its band onto the
  // pile, a low speed means it has not started falling, not that it has landed.
  double min_flight_ = 0;
  double diameter_sum_ = 0;
  std::int64_t steps_ = 0;
  bool settled_ = false;
  std::vector<double> radii_;  // scratch
  FillRecord* record_ = nullptr;
};

// The whole fill at once (export-lammps, the benchmarks): HopperFill advanced to its end,
// recorded into `record` when given.
FillOutcome fill_hopper(Simulation& sim, const RunConfig& config, const Hopper& hopper, Rng& rng,
                        FillRecord* record = nullptr);

}  // namespace clogmap::engine
