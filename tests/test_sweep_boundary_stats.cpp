// The boundary search's statistics against a synthetic oracle (a known logistic, no DEM):
// coverage of the 95 % interval over 200 seeds, a boundary outside the range, a falling
// transition, and purity of the next-round rule.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "sweep/boundary_stats.hpp"

namespace {

using namespace clogmap::sweep;

// Uniform in [0, 1) from the raw 64-bit engine, whose output the standard fixes (the
// distributions' algorithms it leaves to the library).
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Outcome {
  Assessment final;
  std::size_t runs = 0;
};

// Runs one search to its stop against P(clog | x) = the model's logistic at (critical, width, sign).
Outcome search(const SearchSettings& s, double critical, double width, int sign, std::mt19937_64& rng) {
  std::vector<Observation> observations;
  Outcome out;
  while (true) {
    out.final = assess(s, observations, out.runs);
    if (out.final.stop != StopReason::searching) return out;
    for (double x : out.final.next_values) {
      REQUIRE(x >= s.range_lo);
      REQUIRE(x <= s.range_hi);
      observations.push_back({x, uniform(rng) < model_clog_probability(s, x, critical, width, sign)});
      ++out.runs;
    }
  }
}

SearchSettings issue_settings() {
  SearchSettings s;  // the settings of the spec's documented example
  s.range_lo = 1e-5;
  s.range_hi = 1.0;
  s.relative_precision = 0.25;
  s.batch = 4;
  s.max_runs = 64;
  return s;
}

}  // namespace

TEST_CASE(
    "boundary stats: over 200 seeds the 95% interval covers the true critical value in 90-99% of searches (oracle "
    "logistic)") {
  const SearchSettings s = issue_settings();
  int covered = 0, converged = 0, budget = 0;
  double runs = 0;
  constexpr int kSeeds = 200;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    // A different truth each seed, log-uniform over three decades well inside the range;
    // width 0.2 in ln(phi): P(clog) goes from 12 % to 88 % over a factor 1.5 in phi.
    const double critical = std::exp(std::log(1e-4) + uniform(rng) * (std::log(0.1) - std::log(1e-4)));
    const Outcome o = search(s, critical, 0.2, 1, rng);
    runs += static_cast<double>(o.runs);
    converged += o.final.stop == StopReason::converged ? 1 : 0;
    budget += o.final.stop == StopReason::budget ? 1 : 0;
    if (o.final.critical_lo && o.final.critical_hi && *o.final.critical_lo <= critical && critical <= *o.final.critical_hi)
      ++covered;
    CHECK(o.runs <= 64);
  }
  MESSAGE("coverage " << covered << "/" << kSeeds << ", mean runs " << runs / kSeeds << ", converged " << converged
                      << ", budget spent " << budget);
  CHECK(covered >= 180);
  CHECK(covered <= 198);
  CHECK(converged + budget == kSeeds);  // never "outside the range" for a truth inside it
}

TEST_CASE("boundary stats: a sharp transition converges to the precision and covers the truth") {
  SearchSettings s = issue_settings();
  int covered = 0;
  double runs = 0;
  for (int seed = 0; seed < 40; ++seed) {
    std::mt19937_64 rng(1000 + static_cast<std::uint64_t>(seed));
    const Outcome o = search(s, 3e-3, 0.03, 1, rng);
    REQUIRE(o.final.stop == StopReason::converged);
    CHECK(*o.final.critical_hi / *o.final.critical_lo <= 1.25);
    covered += *o.final.critical_lo <= 3e-3 && 3e-3 <= *o.final.critical_hi ? 1 : 0;
    runs += static_cast<double>(o.runs);
  }
  MESSAGE("sharp: coverage " << covered << "/40, mean runs " << runs / 40);
  CHECK(covered >= 36);
  CHECK(runs / 40 < 48);  // well inside the budget
}

TEST_CASE("boundary stats: a boundary beyond the range is reported as outside it, never extrapolated") {
  const SearchSettings s = issue_settings();
  int outside = 0;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(2000 + static_cast<std::uint64_t>(seed));
    // Critical value 30 N/m, range ends at 1: every run drains. Which side the boundary lies
    // on, the data cannot say (the model does not assume the direction), only that it is not
    // inside the range.
    const Outcome o = search(s, 30.0, 0.2, 1, rng);
    if (o.final.stop != StopReason::outside_range) continue;
    ++outside;
    CHECK(o.final.p_above_range + o.final.p_below_range >= 0.95);
    CHECK_FALSE(o.final.critical.has_value());
    CHECK_FALSE(o.final.critical_lo.has_value());
    CHECK_FALSE(o.final.critical_hi.has_value());
    CHECK(o.runs < 32);
  }
  CHECK(outside >= 18);
}

TEST_CASE("boundary stats: a transition falling with the axis (clogs at low values) is found too") {
  SearchSettings s = issue_settings();
  s.scale = AxisScale::linear;
  s.range_lo = 0.5e-3;  // e.g. an orifice in m: small ones clog
  s.range_hi = 3e-3;
  s.relative_precision = 0.1;
  std::mt19937_64 rng(7);
  const Outcome o = search(s, 1.4e-3, 0.05e-3, -1, rng);
  REQUIRE(o.final.critical_lo.has_value());
  REQUIRE(o.final.critical_hi.has_value());
  CHECK(*o.final.critical_lo <= 1.4e-3);
  CHECK(*o.final.critical_hi >= 1.4e-3);
  CHECK(*o.final.critical_hi - *o.final.critical_lo < 0.5e-3);
}

TEST_CASE("boundary stats: the first round spans the range and the rule is a pure function of its inputs") {
  const SearchSettings s = issue_settings();
  const Assessment first = assess(s, {}, 0);
  REQUIRE(first.next_values.size() == 4);
  CHECK(first.next_values.front() == s.range_lo);  // the prior's outer quantiles lie beyond the ends
  CHECK(first.next_values.back() == s.range_hi);
  CHECK(first.stop == StopReason::searching);
  const std::vector<Observation> seen = {{1e-4, false}, {1e-2, true}, {1e-3, false}, {1e-3, true}, {3e-3, true}};
  const Assessment a = assess(s, seen, 5), b = assess(s, seen, 5);
  CHECK(a.next_values == b.next_values);  // bit for bit
  CHECK(*a.critical == *b.critical);
  // The budget: 62 of 64 runs spent leaves a round of 2; 64 stops.
  CHECK(assess(s, seen, 62).next_values.size() == 2);
  CHECK(assess(s, seen, 64).stop == StopReason::budget);
  // The middle of the next round lies where the evidence puts the boundary: between the
  // highest drained and the lowest clogged-only values.
  for (std::size_t k = 1; k + 1 < a.next_values.size(); ++k) {
    CHECK(a.next_values[k] > 1e-4);
    CHECK(a.next_values[k] < 1e-2);
  }
}
