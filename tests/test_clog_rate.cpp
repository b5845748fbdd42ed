// The clog-rate estimator (sweep/clog_rate) on synthetic exponential avalanches of known mean:
// the censored maximum-likelihood <s> and the coverage of its likelihood-ratio interval, the
// exponential check's false-alarm rate and power, and p0 from the first avalanches.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "engine/rng.hpp"
#include "sweep/clog_rate.hpp"

using namespace clogmap;
using sweep::RunAvalanches;

namespace {

double exponential(engine::Rng& rng, double mean) { return -mean * std::log(1.0 - rng.uniform()); }

// One recirculating run: avalanches of exponential size (rounded down to grains) until `grains`
// have passed; the one the count cuts is censored. With p0, the first is an arch at opening
// (size 0) that often.
RunAvalanches synthetic_run(engine::Rng& rng, double mean, double grains, double p0 = 0.0) {
  RunAvalanches run;
  double passed = 0;
  if (rng.uniform() < p0) {
    run.size.push_back(0);
    run.clogged.push_back(true);
  }
  while (true) {
    const double s = std::floor(exponential(rng, mean));
    if (passed + s >= grains) {
      run.size.push_back(static_cast<std::int64_t>(grains - passed));
      run.clogged.push_back(false);
      return run;
    }
    passed += s;
    run.size.push_back(static_cast<std::int64_t>(s));
    run.clogged.push_back(true);
  }
}

}  // namespace

TEST_CASE("clog rate: the censored likelihood's <s> and interval on a hand-made sample") {
  // Three clogs and one censored avalanche: T = 10 + 20 + 30 + 40 = 100, <s> = T / 3.
  const sweep::MeanSizeEstimate e = sweep::estimate_mean_size({10, 20, 30, 40}, {true, true, true, false});
  CHECK(e.clogs == 3);
  CHECK(e.censored == 1);
  CHECK(e.exposure == 100);
  REQUIRE(e.mean.has_value());
  CHECK(*e.mean == doctest::Approx(100.0 / 3));
  // At each end the log-likelihood has fallen by chi2 / 2 from its maximum.
  auto log_l = [&](double mu) { return -3.0 * std::log(mu) - 100.0 / mu; };
  REQUIRE(e.lo.has_value());
  REQUIRE(e.hi.has_value());
  CHECK(2 * (log_l(*e.mean) - log_l(*e.lo)) == doctest::Approx(sweep::kChiSquare1At95).epsilon(1e-9));
  CHECK(2 * (log_l(*e.mean) - log_l(*e.hi)) == doctest::Approx(sweep::kChiSquare1At95).epsilon(1e-9));
  CHECK(*e.lo < *e.mean);
  CHECK(*e.hi > *e.mean);
  // No clog in 500 grains: <s> has a lower bound only.
  const sweep::MeanSizeEstimate none = sweep::estimate_mean_size({500}, {false});
  CHECK_FALSE(none.mean.has_value());
  CHECK_FALSE(none.hi.has_value());
  REQUIRE(none.lo.has_value());
  CHECK(*none.lo == doctest::Approx(2 * 500 / sweep::kChiSquare1At95));
}

TEST_CASE("clog rate: the 95 % interval covers the true <s> in 95 % of synthetic points, censoring handled") {
  // 2000 synthetic grid points of 4 runs passing 600 grains each, <s> = 80: some 30 clogs and
  // 4 censored avalanches a point. Sizes beyond 10 grains are exponential of the same mean.
  engine::Rng rng(11);
  const double mean = 80;
  int covered = 0, below = 0;
  double estimates = 0, naive = 0;
  constexpr int kPoints = 2000;
  for (int p = 0; p < kPoints; ++p) {
    std::vector<RunAvalanches> runs;
    for (int r = 0; r < 4; ++r) runs.push_back(synthetic_run(rng, mean, 600));
    const sweep::PointClogRate c = sweep::clog_rate(runs, 10);
    REQUIRE(c.mean_size.mean.has_value());
    // Flooring the sizes makes them geometric, memoryless too, of mean 1 / (e^(1/<s>) - 1) ~ <s> - 0.5.
    const double truth = 1.0 / std::expm1(1.0 / mean);
    if (*c.mean_size.lo <= truth && truth <= *c.mean_size.hi) ++covered;
    if (*c.mean_size.hi < truth) ++below;
    estimates += *c.mean_size.mean / kPoints;
    // Dropping the censored avalanches instead biases <s> low: the long ones are the cut ones.
    double sum = 0;
    std::size_t k = 0;
    for (const auto& run : runs)
      for (std::size_t a = 0; a < run.size.size(); ++a)
        if (run.clogged[a] && run.size[a] >= 10) {
          sum += static_cast<double>(run.size[a] - 10);
          ++k;
        }
    naive += sum / static_cast<double>(k) / kPoints;
  }
  const double coverage = static_cast<double>(covered) / kPoints;
  MESSAGE("coverage " << coverage << ", mean estimate " << estimates << ", censoring ignored " << naive);
  CHECK(coverage > 0.935);
  CHECK(coverage < 0.965);
  CHECK(below < 0.04 * kPoints);  // both tails, not one
  // T / k is consistent, with the bias of a ratio of order 1/k (k ~ 30 here) upward.
  const double truth = 1.0 / std::expm1(1.0 / mean);
  CHECK(estimates > truth);
  CHECK(estimates < truth * (1.0 + 2.0 / 30));
  CHECK(naive < truth - 5.0);
  // One point of 2000 runs (some 15000 clogs): within 3 %.
  std::vector<RunAvalanches> many;
  for (int r = 0; r < 2000; ++r) many.push_back(synthetic_run(rng, mean, 600));
  CHECK(*sweep::clog_rate(many, 10).mean_size.mean == doctest::Approx(truth).epsilon(0.03));
}

TEST_CASE("clog rate: Stephens' D* flags 5 % of exponential samples and most uniform ones") {
  engine::Rng rng(12);
  int flagged = 0, caught = 0;
  constexpr int kSamples = 4000;
  for (int s = 0; s < kSamples; ++s) {
    std::vector<double> x, u;
    for (int k = 0; k < 40; ++k) {
      x.push_back(exponential(rng, 50));
      u.push_back(rng.uniform(0, 100));
    }
    const sweep::ExponentialCheck e = sweep::exponential_check(x);
    REQUIRE(e.passes.has_value());
    flagged += *e.passes ? 0 : 1;
    caught += *sweep::exponential_check(u).passes ? 0 : 1;
  }
  const double alarm = static_cast<double>(flagged) / kSamples, power = static_cast<double>(caught) / kSamples;
  MESSAGE("false alarms " << alarm << ", uniform caught " << power);
  CHECK(alarm > 0.035);
  CHECK(alarm < 0.065);
  CHECK(power > 0.8);
  // The coefficient of variation of an exponential is 1.
  std::vector<double> big;
  for (int k = 0; k < 20000; ++k) big.push_back(exponential(rng, 7));
  CHECK(*sweep::exponential_check(big).cv == doctest::Approx(1.0).epsilon(0.03));
  CHECK_FALSE(sweep::exponential_check({1, 2, 3, 4}).passes.has_value());  // too few
}

TEST_CASE("clog rate: p0 from the first avalanches, with its Wilson interval and the exponential's share removed") {
  engine::Rng rng(13);
  std::vector<RunAvalanches> runs;
  for (int r = 0; r < 4000; ++r) runs.push_back(synthetic_run(rng, 200, 1000, 0.3));
  const sweep::PointClogRate c = sweep::clog_rate(runs, 10);
  // Arches at opening, plus exponential avalanches that clog within 10 grains.
  const double q = 1 - std::exp(-10.0 / 200);
  REQUIRE(c.p0.has_value());
  CHECK(c.decided == 4000);
  CHECK(*c.p0 == doctest::Approx(0.3 + 0.7 * q).epsilon(0.05));
  CHECK(*c.p0_lo < *c.p0);
  CHECK(*c.p0_hi > *c.p0);
  REQUIRE(c.p0_excess.has_value());
  CHECK(*c.p0_excess == doctest::Approx(0.3).epsilon(0.06));
  // The arches are no part of <s>.
  CHECK(*c.mean_size.mean == doctest::Approx(199.5).epsilon(0.03));
  // A first avalanche that stopped short of the count without a clog decides nothing.
  const sweep::PointClogRate short_run = sweep::clog_rate({RunAvalanches{{3}, {false}}}, 10);
  CHECK(short_run.runs == 1);
  CHECK(short_run.decided == 0);
  CHECK_FALSE(short_run.p0.has_value());
}
