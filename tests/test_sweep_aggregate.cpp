// Repetition statistics: Wilson interval against published values, mean/std, pooling, and the
// fitted boundary log10 phi_c = a + s log10 g on synthetic data with known answers.
#include <doctest/doctest.h>

#include <cmath>

#include "sweep/aggregate.hpp"

namespace {

using clogmap::sweep::json;
namespace sw = clogmap::sweep;
using doctest::Approx;

}  // namespace

TEST_CASE("sweep aggregate: 95% Wilson score interval matches published values to 1e-4") {
  const sw::Interval half = sw::wilson_interval(5, 10);
  CHECK(half.lo == Approx(0.2366).epsilon(1e-4));
  CHECK(half.hi == Approx(0.7634).epsilon(1e-4));
  const sw::Interval one = sw::wilson_interval(1, 10);  // 0.0179 - 0.4042
  CHECK(one.lo == Approx(0.0179).epsilon(2e-3));
  CHECK(one.hi == Approx(0.4042).epsilon(1e-4));
  const sw::Interval none = sw::wilson_interval(0, 10);  // hi = z^2 / (n + z^2)
  CHECK(none.lo == 0.0);
  CHECK(none.hi == Approx(0.27753).epsilon(1e-4));
  const sw::Interval all = sw::wilson_interval(16, 16);  // lo = n / (n + z^2)
  CHECK(all.lo == Approx(0.80639).epsilon(1e-4));
  CHECK(all.hi == 1.0);
}

TEST_CASE("sweep aggregate: mean and sample standard deviation") {
  const sw::Stat s = sw::summarize({1.0, 2.0, 3.0, 4.0});
  CHECK(s.n == 4);
  CHECK(*s.mean == 2.5);
  CHECK(*s.std == Approx(std::sqrt(5.0 / 3.0)));
  CHECK_FALSE(sw::summarize({7.0}).std.has_value());
  CHECK_FALSE(sw::summarize({}).mean.has_value());
}

TEST_CASE("sweep aggregate: a weighted mean and spread reduce to the plain ones for equal weights") {
  const sw::Stat plain = sw::summarize({1.0, 2.0, 3.0, 4.0});
  const sw::Stat equal = sw::summarize_weighted({1.0, 2.0, 3.0, 4.0}, {5.0, 5.0, 5.0, 5.0});
  CHECK(equal.n == 4);
  CHECK(*equal.mean == Approx(*plain.mean));
  CHECK(*equal.std == Approx(*plain.std));
  const sw::Stat one = sw::summarize_weighted({2.0, 8.0}, {1.0, 0.0});  // a zero weight is no run
  CHECK(one.n == 1);
  CHECK(*one.mean == 2.0);
  CHECK_FALSE(one.std.has_value());
}

TEST_CASE("sweep aggregate: boundary fit recovers a known line and its slope error") {
  // Crossings placed at log10 phi_c = -2.2, -1.5, -1.0 for log10 g = -2, -1, 0: least squares
  // gives s = 0.6, a = -0.96667, SE(s) = sqrt(SSR / (n - 2) / Sxx) = 0.057735.
  const std::vector<double> g = {0.01, 0.1, 1.0};
  const double y[3] = {-2.2, -1.5, -1.0};
  std::vector<double> phi;
  for (double yi : y) {
    phi.push_back(std::pow(10.0, yi - 0.1));
    phi.push_back(std::pow(10.0, yi + 0.1));
  }
  std::sort(phi.begin(), phi.end());
  std::vector<std::vector<std::optional<double>>> p(3, std::vector<std::optional<double>>(phi.size()));
  for (std::size_t gi = 0; gi < 3; ++gi)
    for (std::size_t fi = 0; fi < phi.size(); ++fi) {
      const double l = std::log10(phi[fi]) - y[gi];
      p[gi][fi] = l < -0.15 ? 0.0 : l < 0 ? 0.25 : l < 0.15 ? 0.75 : 1.0;  // linear through 0.5 at y
    }
  const sw::BoundaryFit fit = sw::fit_boundary(g, phi, p);
  REQUIRE(fit.g.size() == 3);
  for (int i = 0; i < 3; ++i) CHECK(std::log10(fit.phi_c[i]) == Approx(y[i]).epsilon(1e-9));
  CHECK(*fit.slope == Approx(0.6).epsilon(1e-9));
  CHECK(*fit.intercept == Approx(-0.966667).epsilon(1e-5));
  CHECK(*fit.slope_stderr == Approx(0.057735).epsilon(1e-5));
}

TEST_CASE("sweep aggregate: a smooth synthetic map with s = 0.6 is fitted exactly and too few crossings give no fit") {
  const double a = -1.0, s = 0.6;
  const std::vector<double> g = {0.01, 0.05, 0.1, 0.5, 1.0};
  std::vector<double> phi = {0.0};  // phi = 0 has no log: skipped
  for (int k = 0; k <= 8; ++k) phi.push_back(std::pow(10.0, -4.0 + 0.5 * k));
  std::vector<std::vector<std::optional<double>>> p(g.size(), std::vector<std::optional<double>>(phi.size()));
  for (std::size_t gi = 0; gi < g.size(); ++gi)
    for (std::size_t fi = 0; fi < phi.size(); ++fi) {
      if (phi[fi] == 0) {
        p[gi][fi] = 0.9;  // would be a crossing if phi = 0 were not skipped
        continue;
      }
      const double d = std::log10(phi[fi]) - (a + s * std::log10(g[gi]));
      p[gi][fi] = std::clamp(0.5 + d / 2, 0.0, 1.0);  // linear within a decade of phi_c
    }
  p[2][3].reset();  // a missing probability is stepped over
  const sw::BoundaryFit fit = sw::fit_boundary(g, phi, p);
  CHECK(fit.g.size() == 5);
  CHECK(*fit.slope == Approx(s).epsilon(1e-9));
  CHECK(*fit.intercept == Approx(a).epsilon(1e-9));
  CHECK(*fit.slope_stderr == Approx(0.0).epsilon(1e-9));

  const sw::BoundaryFit one = sw::fit_boundary({1.0}, phi, {p[0]});
  CHECK(one.g.size() == 1);
  CHECK_FALSE(one.slope.has_value());
  std::vector<std::vector<std::optional<double>>> never(2, std::vector<std::optional<double>>(phi.size(), 0.0));
  CHECK(sw::fit_boundary({0.1, 1.0}, phi, never).g.empty());
}

TEST_CASE("sweep aggregate: P(clog) counts timeouts and wall_stuck runs as not clogged, unstable and failed not at all") {
  const sw::SweepSpec spec = sw::parse_spec(json::parse(R"({"name": "a", "base": {"particles": {"count": 100}},
      "grid": {"gravity_G": [1.0]}, "repetitions": 6})"));
  const sw::TaskSet tasks = sw::expand_tasks(spec);
  const char* statuses[] = {"clogged", "drained", "timeout", "wall_stuck", "unstable", "failed"};
  std::vector<json> records(tasks.tasks.size());
  for (const sw::Task& t : tasks.tasks)
    records[t.index] = {{"status", statuses[t.repetition]}, {"result", {{"discharged_fraction", 0.5}}}};
  // Held by value: a reference into the temporary's points would dangle.
  const sw::Aggregate aggregate = sw::aggregate(spec, tasks, records);
  const sw::PointSummary& p = aggregate.points.at(0);
  CHECK(p.timeout == 1);
  CHECK(p.wall_stuck == 1);
  CHECK(p.counted() == 4);
  CHECK(*p.clog_probability == 0.25);  // 1 clogged of the 4 runs that say whether it clogs
  const sw::Interval ci = sw::wilson_interval(1, 4);
  CHECK(*p.clog_probability_lo == ci.lo);
  CHECK(*p.clog_probability_hi == ci.hi);
  CHECK(p.observables[0].n == 4);  // the same 4 runs carry the point's observables
}

TEST_CASE("sweep aggregate: counts and probability and means and profiles and pooled histograms per grid point") {
  const sw::SweepSpec spec = sw::parse_spec(json::parse(R"({"name": "a", "base": {"particles": {"count": 100}},
      "grid": {"gravity_G": [1.0, 0.1], "material.cohesion_N_per_m": [0.01, 0.1]}, "repetitions": 4})"));
  const sw::TaskSet tasks = sw::expand_tasks(spec);
  std::vector<json> records(tasks.tasks.size());
  // Point p clogs in p of its 4 repetitions; point 0's last run is unstable, point 1's failed.
  for (const sw::Task& t : tasks.tasks) {
    if (t.point == 3 && t.repetition == 3) continue;  // not run yet
    std::string status = t.repetition < static_cast<int>(t.point) ? "clogged" : "drained";
    if (t.point == 0 && t.repetition == 3) status = "unstable";
    if (t.point == 1 && t.repetition == 3) status = "failed";
    json counts = json::array();
    for (int b = 0; b < clogmap::engine::BondHistogram::kBins; ++b) counts.push_back(b == 20 ? 2 : 0);
    json bond = {{"samples", 3}, {"histogram", {{"counts", counts}, {"zero", 1}, {"below", 0}, {"above", 0}}}};
    json result = {{"status", status},
                   {"discharged_fraction", 0.1 * t.repetition},
                   {"flow_rate_per_s", status == "drained" ? json(100.0 + t.repetition) : json(nullptr)},
                   {"exit_times_s", {0.0, 1.0, 2.0, 3.0, 4.0}},  // the profile window holds 3 exits
                   {"throat_profile",
                    {{"x_m", {-4.5, -3.5, -2.5, -1.5, -0.5, 0.5, 1.5, 2.5, 3.5, 4.5}},
                     {"v_m_per_s", t.repetition == 2 ? json{nullptr, 9, 9, 9, 9, 9, 9, 9, 9, 9}
                                                     : json{1, 1.0 * t.repetition, 1, 1, 1, 1, 1, 1, 1, 1}},
                     {"count", t.repetition == 2 ? json{0, 1, 1, 1, 1, 1, 1, 1, 1, 1}
                                                 : json{3, 3, 3, 3, 3, 3, 3, 3, 3, 3}}}},
                   {"bond_number", {{"at_plug_removal", bond}, {"during_flow", bond}}}};
    records[t.index] = {{"status", status}, {"result", status == "failed" ? json(nullptr) : result}};
  }
  const sw::Aggregate agg = sw::aggregate(spec, tasks, records);
  REQUIRE(agg.points.size() == 4);
  const sw::PointSummary& p0 = agg.points[0];
  CHECK(p0.recorded == 4);
  CHECK(p0.drained == 3);
  CHECK(p0.unstable == 1);
  CHECK(*p0.clog_probability == 0.0);
  CHECK(*p0.observables[0].mean == Approx(0.1));  // discharged_fraction of reps 0, 1, 2
  CHECK(*p0.observables[1].mean == Approx(101.0));
  CHECK(*p0.observables[1].std == Approx(1.0));
  CHECK(p0.observables[3].n == 0);  // clog_time_s: no value in any run
  // Each bin pools its crossings: repetition 2 (1 crossing a bin, none in bin 0) weighs 1/3 of
  // repetitions 0 and 1 (3 each); rep 3 is unstable. Bin 2 holds 1, 1, 9 with weights 3, 3, 1.
  CHECK(p0.throat_v[0].n == 2);
  CHECK(*p0.throat_v[0].mean == Approx(1.0));
  CHECK(*p0.throat_v[0].std == Approx(0.0));
  CHECK(*p0.throat_v[1].mean == Approx(12.0 / 7.0));  // (3 * 0 + 3 * 1 + 1 * 9) / 7
  CHECK(p0.throat_v[2].n == 3);
  CHECK(*p0.throat_v[2].mean == Approx(15.0 / 7.0));
  CHECK(*p0.throat_v[2].std == Approx(std::sqrt(12.8)));  // sum w (v - m)^2 / (V1 - V2 / V1)
  CHECK(p0.bond_during_flow.counts[20] == 6);  // pooled over the 3 usable runs
  CHECK(p0.bond_during_flow.zero == 3);
  CHECK(p0.bond_during_flow.samples == 9);
  CHECK(agg.throat_x_m[0] == -4.5);
  const sw::PointSummary& p1 = agg.points[1];
  CHECK(p1.failed == 1);
  CHECK(p1.clogged == 1);
  CHECK(*p1.clog_probability == Approx(1.0 / 3.0));
  const sw::PointSummary& p3 = agg.points[3];
  CHECK(p3.recorded == 3);
  CHECK(*p3.clog_probability == 1.0);
  CHECK(*p3.clog_probability_lo == Approx(sw::wilson_interval(3, 3).lo));
  // Both boundary axes exist: one slice; g = 1 rises 0 -> 1/3 (no crossing), g = 0.1 rises 2/4 at 0.01.
  REQUIRE(agg.slices.size() == 1);
  CHECK(agg.slices[0].points.size() == 4);
}

TEST_CASE("sweep aggregate: a profile counts only when its window holds half as many crossings as exits") {
  // Exits at 0..7 s: the window [1.75, 5.25] s holds the 4 exits at 2, 3, 4 and 5 s.
  auto run = [](std::initializer_list<int> counts, double v) {
    json tp = {{"x_m", json::array()}, {"v_m_per_s", json::array()}, {"count", json::array()}};
    for (const int c : counts) {
      tp["count"].push_back(c);
      tp["v_m_per_s"].push_back(c > 0 ? json(v) : json(nullptr));
    }
    return json{{"status", "clogged"}, {"exit_times_s", {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0}}, {"throat_profile", tp}};
  };
  CHECK(sw::throat_profile_is_flow(run({0, 0, 0, 0, 1, 1, 0, 0, 0, 0}, 1.0)));   // 2 of 4: flow
  CHECK_FALSE(sw::throat_profile_is_flow(run({0, 0, 0, 0, 1, 0, 0, 0, 0, 0}, 1.0)));  // 1 of 4: column
  json no_exits = run({0, 0, 0, 0, 1, 1, 0, 0, 0, 0}, 1.0);
  no_exits.erase("exit_times_s");
  CHECK_FALSE(sw::throat_profile_is_flow(no_exits));

  const sw::SweepSpec spec = sw::parse_spec(json::parse(R"({"name": "a", "base": {"particles": {"count": 100}},
      "grid": {"gravity_G": [1.0]}, "repetitions": 3})"));
  const sw::TaskSet tasks = sw::expand_tasks(spec);
  std::vector<json> records(tasks.tasks.size());
  // Repetitions 0 and 1 flowed (3 crossings a bin, 2.0 and 4.0 m/s); repetition 2 is a column
  // whose lone crossing in bin 4 is fast (100 m/s): it must not move the profile.
  const json results[3] = {run({3, 3, 3, 3, 3, 3, 3, 3, 3, 3}, 2.0), run({3, 3, 3, 3, 3, 3, 3, 3, 3, 3}, 4.0),
                           run({0, 0, 0, 0, 1, 0, 0, 0, 0, 0}, 100.0)};
  for (const sw::Task& t : tasks.tasks)
    records[t.index] = {{"status", "clogged"}, {"result", results[t.repetition]}};
  const sw::Aggregate agg = sw::aggregate(spec, tasks, records);
  const sw::PointSummary& p = agg.points[0];
  CHECK(p.clogged == 3);
  CHECK(p.throat_column_runs == 1);
  CHECK(p.throat_v[4].n == 2);
  CHECK(*p.throat_v[4].mean == Approx(3.0));
  CHECK(*p.throat_v[4].std == Approx(std::sqrt(2.0)));
}

TEST_CASE("result keys: one registry for the result JSON, the averages and the per-task columns") {
  namespace cfg = clogmap::config;
  clogmap::engine::RunResult r;
  r.discharged_fraction = 0.25;
  r.flow_rate_per_s = 12.5;
  r.steps = 123;
  const json out = cfg::result_to_json(r, json::object());
  for (const cfg::ResultScalar& s : cfg::kResultScalars) {
    CAPTURE(s.key);
    REQUIRE(out.contains(s.key));
    CHECK(out[s.key] == s.value(r));
  }
  CHECK(out["discharged_fraction"] == 0.25);
  CHECK(out["flow_rate_per_s"] == 12.5);
  CHECK(out["flow_rate_kg_per_s"].is_null());  // optional and unset: null, not 0
  CHECK(out["steps"].is_number_integer());
  // The averaged observables are exactly the per_point entries, in the CSV's column order.
  std::vector<std::string> averaged;
  for (const cfg::ResultScalar& s : sw::kObservables) averaged.push_back(s.key);
  CHECK(averaged == std::vector<std::string>{"discharged_fraction", "flow_rate_per_s", "flow_rate_kg_per_s", "clog_time_s",
                                             "avalanche_size", "restarts", "mean_speed_m_per_s", "packing_fraction"});
  // Wall-clock figures never reach the outputs (they would differ from machine to machine).
  for (const auto& list : {std::vector<cfg::ResultScalar>(sw::kObservables.begin(), sw::kObservables.end()),
                           std::vector<cfg::ResultScalar>(sw::kTaskOnlyColumns.begin(), sw::kTaskOnlyColumns.end())})
    for (const cfg::ResultScalar& s : list) {
      CHECK(std::string(s.key) != "wall_time_s");
      CHECK(std::string(s.key) != "particle_steps_per_s");
    }
}
