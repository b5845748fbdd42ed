// What one simulation reports (docs/model.md §5): the engine fills it, config/ turns it into
// JSON, the sweep aggregates it. Times are measured from plug removal unless named fill_*.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace clogmap::engine {

// wall_stuck: the flow stopped as for a clog, but with the orifice open (docs/model.md §4): the
// disks left cling to the walls, no arch holds them. It counts as not clogged.
enum class RunStatus { drained, clogged, timeout, unstable, wall_stuck };
const char* to_string(RunStatus status);

// Log-spaced histogram of the granular Bond number; zero values are counted apart.
struct BondHistogram {
  static constexpr double kLog10Min = -4.0;
  static constexpr double kLog10Max = 8.0;
  static constexpr int kBinsPerDecade = 4;
  static constexpr int kBins = static_cast<int>((kLog10Max - kLog10Min) * kBinsPerDecade);
  std::array<std::uint64_t, kBins> counts{};
  std::uint64_t zero = 0;       // particles whose contacts carry no cohesion (phi = 0)
  std::uint64_t below = 0;      // Bo < 10^kLog10Min (but > 0)
  std::uint64_t above = 0;      // Bo >= 10^kLog10Max
  std::uint64_t samples = 0;    // all particles counted, zero included
  double sum = 0.0;             // of Bo over all samples
  double sum_log = 0.0;         // of ln Bo over the positive samples
  std::uint64_t positive = 0;

  void add(double bond);
  std::optional<double> mean() const;
  std::optional<double> geometric_mean() const;
  static double bin_lower_edge(int bin);
};

struct ThroatProfile {
  static constexpr int kBins = 10;
  std::array<double, kBins> x_m{};            // bin centres across the throat, 0 = axis [m]
  std::array<std::optional<double>, kBins> v_m_per_s{};  // mean -v_y of crossings [m/s]
  std::array<std::uint64_t, kBins> count{};
  std::optional<double> peak_m_per_s;         // largest bin mean
  std::optional<double> flatness;             // v(|x| = 0.4 D) / v(0)

  // Crossings count when they fall in the middle 50 % of the flow duration, from the first
  // exit to the last (inclusive at both ends).
  struct Window {
    double from_s, to_s;
  };
  static Window window(double first_exit_s, double last_exit_s) {
    const double duration = last_exit_s - first_exit_s;
    return {first_exit_s + 0.25 * duration, first_exit_s + 0.75 * duration};
  }
};

struct SpeedStats {
  double mean_m_per_s = 0.0;  // mean |v| over all samples
  double std_m_per_s = 0.0;
  double vy_p5_m_per_s = 0.0;   // 5th percentile of v_y
  double vy_p95_m_per_s = 0.0;  // 95th percentile of v_y
  std::uint64_t samples = 0;
  double histogram_max_m_per_s = 0.0;   // |v| histogram spans [0, max)
  std::vector<std::uint64_t> histogram;  // |v| counts, equal bins
};

struct ExitEvent {
  double time_s;
  double x_m;
  double vx_m_per_s;
  double vy_m_per_s;
  double radius_m;
};

// One particle state of a snapshot (disk in the x-y plane).
struct SnapshotParticle {
  std::uint32_t id;
  double radius_m, x_m, y_m, vx_m_per_s, vy_m_per_s, omega_rad_per_s;
};
struct Snapshot {
  std::string label;  // "plug_removal" | "end"
  std::int64_t step = 0;
  double time_s = 0.0;
  std::vector<SnapshotParticle> particles;
};

// One avalanche of a recirculating run: the flow that began at plug removal (the first) or at a
// tap, its exits, and whether it ended in a clog (false: the run ended while it flowed, or
// stopped another way; its size is then a lower bound, a censored one).
struct Avalanche {
  double start_s = 0.0;      // plug removal (0) or the tap
  double last_exit_s = 0.0;  // its last exit; meaningless when size == 0
  double end_s = 0.0;        // when the clog was called, or the run's end
  std::int64_t size = 0;     // exits
  bool clogged = false;
};

struct RunResult {
  RunStatus status = RunStatus::timeout;
  std::string unstable_reason;  // step and particle, when status == unstable
  int n_particles = 0;
  int discharged = 0;
  double discharged_fraction = 0.0;
  std::optional<double> flow_rate_per_s;     // middle 50% of the discharge
  std::optional<double> flow_rate_kg_per_s;
  std::optional<double> clog_time_s;         // last exit before the final clog
  std::optional<int> avalanche_size;         // discharged before the final clog
  int restarts = 0;                          // flow resumed after a pause > tau
  // With unclog_taps > 0: every avalanche that ended in a clog (the first from plug removal,
  // the others from a tap), and the taps that freed no disk. avalanche_size is then the first.
  std::vector<int> avalanche_sizes;
  int failed_taps = 0;
  // With recirculate: every avalanche in order, the last one open (censored) unless the run
  // ended at a clog. A tap that freed no disk is an avalanche of size 0.
  std::vector<Avalanche> avalanches;
  SpeedStats speed;
  ThroatProfile throat_profile;
  BondHistogram bond_at_plug_removal;
  BondHistogram bond_during_flow;
  std::vector<ExitEvent> exits;
  double dt_s = 0.0;
  std::int64_t steps = 0;       // fill included
  std::int64_t fill_steps = 0;
  double sim_time_s = 0.0;      // after plug removal
  double fill_time_s = 0.0;     // simulated fill time
  bool fill_settled = true;     // false: fill hit its time cap before the speed criterion
  double packing_fraction = 0.0;  // settled fill, disk area / hopper area below the fill top
  double t_drain_estimate_s = 0.0;  // Beverloo estimate used for tau and the default t_max
  double max_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t particle_steps = 0;  // sum over steps of particles present, fill included
  // The cost ledger: particle_steps split into the fill, the discharge up to the last exit,
  // and the tail after it (the clog criterion's wait, or a timeout's end without exits).
  std::uint64_t fill_particle_steps = 0;
  std::uint64_t discharge_particle_steps = 0;
  std::uint64_t tail_particle_steps = 0;
  double tail_time_s = 0.0;          // simulated time after the last exit (from plug removal if none)
  double max_overlap_ratio_seen = 0.0;  // largest overlap / R_eff (wall: / R) of any step, fill included
  double particle_steps_per_s = 0.0;
  std::uint64_t seed = 0;
  std::vector<Snapshot> snapshots;  // only when asked for
};

}  // namespace clogmap::engine
