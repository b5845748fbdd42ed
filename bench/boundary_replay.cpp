// The boundary search replayed on a synthetic oracle shaped like the headline search
// (science/specs/phi_c_of_g.json): six gravities, each with the critical cohesion and width
// that search fitted and the core-seconds its runs took, so that a strategy's cost is counted
// in core-hours of the real hopper rather than in runs. Each replay draws every run's outcome
// from the logistic model (sweep/boundary_stats.hpp model_clog_probability) and runs the
// search until it stops; a strategy is scored by the core-hours until every gravity's 95 %
// interval is within the asked factor, and by how often the intervals contain the truth.
//
//   build/bench_boundary_replay [replays = 200] [strategy = both | independent | joint]
//
// Both strategies replay the same seeds in one run, so the ratios are measured side by side.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "sweep/boundary_stats.hpp"
#include "sweep/joint_search.hpp"

namespace {

using namespace clogmap::sweep;

// From results/phi_c_of_g: critical and width per gravity from results.h5 /boundary (=
// boundary.csv: posterior medians, width in ln(phi)), and the mean wall_time_s of the 32
// journal records of each gravity (journal.log), one core per run.
struct Truth {
  double gravity_G, critical_N_per_m, width_ln, seconds_per_run;
};
const Truth kTruths[] = {
    {1.0, 0.001510810205188822, 0.682937791214208, 73.25734261815626},
    {0.38, 0.0012373015412187314, 0.22062733883370514, 109.13039776721875},
    {0.16, 0.0006847664937865154, 0.1254002542857117, 191.5602356239063},
    {0.1, 0.0004207172782762807, 0.682937791214208, 355.5333675961561},
    {0.05, 0.0002429340110193355, 0.38816845243342385, 562.0434864399689},
    {0.01, 5.7224250327210356e-05, 0.38816845243342385, 822.8334909420937},
};
constexpr std::size_t kPoints = sizeof kTruths / sizeof kTruths[0];

// The headline spec's boundary block, with a budget that does not bind (a width of 0.68 in
// ln(phi) needs about 200 runs for a factor of 1.5).
SearchSettings settings() {
  SearchSettings s;
  s.range_lo = 1e-6;
  s.range_hi = 0.1;
  s.probability = 0.5;
  s.relative_precision = 0.5;
  s.batch = 4;
  s.max_runs = 2000;
  return s;
}

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Interval {
  bool present = false;
  double lo = 0, hi = 0;
};

struct Replay {
  double core_s = 0;
  std::size_t runs[kPoints] = {};
  Interval intervals[kPoints];
  bool converged = false;  // every point's interval within the factor
};

// One oracle per point and seed, so that both strategies see statistically identical worlds.
struct Oracle {
  std::vector<std::mt19937_64> rng;
  explicit Oracle(int seed) {
    for (std::size_t p = 0; p < kPoints; ++p) rng.emplace_back(static_cast<std::uint64_t>(seed) * 1000003u + p);
  }
  bool clogs(const SearchSettings& s, std::size_t p, double x) {
    return uniform(rng[p]) < model_clog_probability(s, x, kTruths[p].critical_N_per_m, kTruths[p].width_ln, 1);
  }
};

Replay independent(int seed) {
  const SearchSettings s = settings();
  Oracle oracle(seed);
  Replay out;
  out.converged = true;
  for (std::size_t p = 0; p < kPoints; ++p) {
    std::vector<Observation> seen;
    Assessment a;
    while ((a = assess(s, seen, seen.size())).stop == StopReason::searching)
      for (const double x : a.next_values) seen.push_back({x, oracle.clogs(s, p, x)});
    out.runs[p] = seen.size();
    out.core_s += static_cast<double>(seen.size()) * kTruths[p].seconds_per_run;
    out.converged = out.converged && a.stop == StopReason::converged;
    if (a.critical_lo && a.critical_hi) out.intervals[p] = {true, *a.critical_lo, *a.critical_hi};
  }
  return out;
}

Replay joint(int seed) {
  const SearchSettings s = settings();
  Oracle oracle(seed);
  std::vector<JointPointInput> points(kPoints);
  for (std::size_t p = 0; p < kPoints; ++p) {
    points[p].outer = kTruths[p].gravity_G;
    points[p].seconds_per_run = kTruths[p].seconds_per_run;
  }
  Replay out;
  JointRound round;
  while (!(round = plan_joint_round(s, points)).stopped)
    for (std::size_t p = 0; p < kPoints; ++p)
      for (const double x : round.next_values[p]) {
        points[p].observations.push_back({x, oracle.clogs(s, p, x)});
        ++points[p].runs_used;
      }
  out.converged = true;
  for (std::size_t p = 0; p < kPoints; ++p) {
    out.runs[p] = points[p].runs_used;
    out.core_s += static_cast<double>(points[p].runs_used) * kTruths[p].seconds_per_run;
    const ReportedInterval& r = round.reported[p];
    out.converged = out.converged && r.converged;
    if (r.critical_lo && r.critical_hi) out.intervals[p] = {true, *r.critical_lo, *r.critical_hi};
  }
  return out;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double k = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(k);
  return i + 1 < v.size() ? v[i] + (v[i + 1] - v[i]) * (k - static_cast<double>(i)) : v.back();
}

struct Summary {
  double mean_h = 0, median_h = 0, p90_h = 0;
  double runs[kPoints] = {}, covered[kPoints] = {};
  double covered_all = 0;
  int converged = 0;
};

Summary summarise(const std::vector<Replay>& replays) {
  Summary s;
  std::vector<double> hours;
  for (const Replay& r : replays) {
    hours.push_back(r.core_s / 3600.0);
    s.converged += r.converged ? 1 : 0;
    for (std::size_t p = 0; p < kPoints; ++p) {
      s.runs[p] += static_cast<double>(r.runs[p]);
      const double truth = kTruths[p].critical_N_per_m;
      const bool in = r.intervals[p].present && r.intervals[p].lo <= truth && truth <= r.intervals[p].hi;
      s.covered[p] += in ? 1.0 : 0.0;
    }
  }
  const double n = static_cast<double>(replays.size());
  for (double h : hours) s.mean_h += h / n;
  s.median_h = quantile(hours, 0.5);
  s.p90_h = quantile(hours, 0.9);
  for (std::size_t p = 0; p < kPoints; ++p) {
    s.covered_all += s.covered[p] / (n * kPoints);
    s.runs[p] /= n;
    s.covered[p] /= n;
  }
  return s;
}

void print_row(const char* name, const Summary& s, int replays) {
  std::printf("%-12s %8.2f %8.2f %8.2f %6d/%-4d", name, s.mean_h, s.median_h, s.p90_h, s.converged, replays);
  for (std::size_t p = 0; p < kPoints; ++p) std::printf(" %5.0f/%3.0f%%", s.runs[p], 100 * s.covered[p]);
  std::printf(" %6.1f%%\n", 100 * s.covered_all);
}

}  // namespace

int main(int argc, char** argv) {
  const int replays = argc >= 2 ? std::atoi(argv[1]) : 200;
  const std::string which = argc >= 3 ? argv[2] : "both";
  if (replays < 1 || (which != "both" && which != "independent" && which != "joint")) {
    std::fprintf(stderr, "usage: bench_boundary_replay [replays >= 1] [both | independent | joint]\n");
    return 2;
  }
  const SearchSettings s = settings();
  std::printf("boundary replay: %d replays, synthetic truths of results/phi_c_of_g, range [%g, %g] N/m, "
              "factor %.2f, batch %d\n",
              replays, s.range_lo, s.range_hi, 1 + s.relative_precision, s.batch);
  std::printf("%-12s %8s %8s %8s %11s", "strategy", "mean h", "median h", "p90 h", "converged");
  for (const Truth& t : kTruths) std::printf(" %10s", (std::to_string(t.gravity_G).substr(0, 4) + " G").c_str());
  std::printf(" %7s\n", "covered");
  std::printf("%-12s %8s %8s %8s %11s", "", "core", "core", "core", "");
  for (std::size_t p = 0; p < kPoints; ++p) std::printf(" %10s", "runs/cov");
  std::printf(" %7s\n", "overall");
  Summary old_s, new_s;
  if (which != "joint") {
    std::vector<Replay> r;
    for (int seed = 0; seed < replays; ++seed) r.push_back(independent(seed));
    old_s = summarise(r);
    print_row("independent", old_s, replays);
  }
  if (which != "independent") {
    std::vector<Replay> r;
    for (int seed = 0; seed < replays; ++seed) r.push_back(joint(seed));
    new_s = summarise(r);
    print_row("joint", new_s, replays);
  }
  if (which == "both")
    std::printf("joint / independent core-hours: mean %.2f, median %.2f, p90 %.2f (target <= 0.33, coverage >= 90%%)\n",
                new_s.mean_h / old_s.mean_h, new_s.median_h / old_s.median_h, new_s.p90_h / old_s.p90_h);
  return 0;
}
