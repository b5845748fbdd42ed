// The joint boundary search: the smooth model's fit and covariance (sweep/joint_model.hpp),
// its lack-of-fit test, the partial pooling (the scatter tau, and what a point reports), the replay of global rounds from a journal in any order, and the spec
// key that selects it. Synthetic outcomes, no engine.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "config/run_config_json.hpp"
#include "sweep/boundary.hpp"
#include "sweep/hash.hpp"
#include "sweep/joint_model.hpp"
#include "sweep/joint_search.hpp"

namespace {

using namespace clogmap::sweep;

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// A quadratic centre and a linear ln width in v, in the search coordinate u (ln phi).
const double kTrue[] = {-7.5, 1.2, -0.3, std::log(0.3), 0.4};

std::vector<ModelDatum> synthetic(int runs_per_point, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<ModelDatum> data;
  for (int i = 0; i < 6; ++i) {
    const double v = -1.0 + 0.4 * i;
    const double c = kTrue[0] + kTrue[1] * v + kTrue[2] * v * v, w = std::exp(kTrue[3] + kTrue[4] * v);
    for (int r = 0; r < runs_per_point; ++r) {
      const double u = c + (6 * uniform(rng) - 3) * w;
      data.push_back({v, u, uniform(rng) < sigmoid((u - c) / w), 1.0});
    }
  }
  return data;
}

ModelPrior weak_prior() {
  ModelPrior p;
  p.centre_mean = -8.0;
  p.centre_sd = 6.0;
  p.centre_slope_sd = 6.0;
  p.ln_width_mean = std::log(0.5);
  p.ln_width_sd = 1.5;
  p.ln_width_slope_sd = 1.0;
  return p;
}

SweepSpec spec_of(const std::string& boundary_extra, const std::string& grid = "[1.0, 0.38, 0.16, 0.05]") {
  return parse_spec(json::parse(
      R"({"name": "j", "base": {"particles": {"count": 60}}, "grid": {"gravity_G": )" + grid +
      R"(}, "boundary": {"axis": "material.cohesion_N_per_m", "range": [1e-6, 0.1], "batch": 4,
           "max_runs_per_point": 64, "relative_precision": 1.0)" +
      boundary_extra + "}}"));
}

// Every pending run answered from a logistic in ln phi whose centre falls with ln g, its
// outcome drawn from the run's own id: a run's outcome does not depend on when it is asked.
std::vector<json> answer(const SweepSpec& spec, const TaskSet& outer, const BoundaryPlan& plan) {
  std::vector<json> records;
  for (const BoundaryRun* run : plan.pending()) {
    const double g = spec.grid[0].values[outer.points[run->task.point].axis_index[0]].get<double>();
    const double z = (std::log(run->value) - (std::log(1e-3) + 0.6 * std::log(g))) / 0.3;
    const double draw = static_cast<double>(run->task.id >> 11) * 0x1.0p-53;
    records.push_back({{"id", hex64(run->task.id)},
                       {"point", run->task.point},
                       {"status", draw < sigmoid(z) ? "clogged" : "drained"},
                       {"result", nullptr}});
  }
  return records;
}

}  // namespace

TEST_CASE("joint model: the fit recovers a known centre and width within 3 standard errors") {
  const std::vector<ModelDatum> data = synthetic(400, 7);
  const ModelFit fit = fit_model_either_sign(data, {2, 1, 1, 0.0}, weak_prior());
  REQUIRE(fit.converged);
  CHECK(fit.shape.sign == 1);
  for (int k = 0; k < 5; ++k) {
    const double se = std::sqrt(fit.covariance(k, k));
    INFO("coefficient " << k << ": " << fit.coefficients[k] << " +- " << se << ", true " << kTrue[k]);
    CHECK(std::fabs(fit.coefficients[k] - kTrue[k]) < 3 * se);
    CHECK(se < 0.15);  // 2400 runs pin every coefficient: a loose fit cannot pass by its errors alone
  }
  // The centre at a point and its variance come from the same coefficients and covariance.
  const Eigen::VectorXd g = fit.centre_basis(0.4);
  CHECK(fit.centre(0.4) == doctest::Approx(g.dot(fit.coefficients)));
  CHECK(fit.centre_variance(0.4) == doctest::Approx(g.dot(fit.covariance * g)));
}

TEST_CASE("joint model: the Newton solver's covariance is the inverse of the finite-difference Hessian") {
  const std::vector<ModelDatum> data = synthetic(60, 3);
  const ModelShape shape{2, 1, 1, 0.0};
  const ModelPrior prior = weak_prior();
  const ModelFit fit = fit_model(data, shape, prior);
  REQUIRE(fit.converged);
  const auto f = [&](const Eigen::VectorXd& t) { return penalised_log_likelihood(data, shape, prior, t); };
  // At the optimum and away from it (where the Hessian's second-derivative-of-z terms matter).
  for (const double offset : {0.0, 0.3}) {
    const Eigen::VectorXd at = fit.coefficients + Eigen::VectorXd::Constant(5, offset);
    Eigen::VectorXd gradient;
    Eigen::MatrixXd hessian;
    penalised_log_likelihood(data, shape, prior, at, &gradient, &hessian);
    constexpr double h = 1e-4;
    Eigen::MatrixXd numeric(5, 5);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) {
        Eigen::VectorXd pp = at, pm = at, mp = at, mm = at;
        pp[i] += h, pp[j] += h;
        pm[i] += h, pm[j] -= h;
        mp[i] -= h, mp[j] += h;
        mm[i] -= h, mm[j] -= h;
        numeric(i, j) = (f(pp) - f(pm) - f(mp) + f(mm)) / (4 * h * h);
      }
    INFO("offset " << offset << "\nanalytic\n" << hessian << "\nnumeric\n" << numeric);
    CHECK((hessian - numeric).cwiseAbs().maxCoeff() < 1e-4 * (1 + numeric.cwiseAbs().maxCoeff()));
    if (offset == 0.0) {
      CHECK(gradient.cwiseAbs().maxCoeff() < 1e-6);
      const Eigen::MatrixXd inverse = (-numeric).inverse();
      CHECK((fit.covariance - inverse).cwiseAbs().maxCoeff() < 1e-3 * inverse.cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("joint model: chi-square survival matches known values") {
  CHECK(chi_square_survival(3.841458820694124, 1) == doctest::Approx(0.05).epsilon(1e-9));
  CHECK(chi_square_survival(14.067140449340169, 7) == doctest::Approx(0.05).epsilon(1e-9));
  CHECK(chi_square_survival(2.0, 2) == doctest::Approx(std::exp(-1.0)).epsilon(1e-12));
  CHECK(chi_square_survival(0.0, 3) == 1.0);
}

TEST_CASE("joint search: the lack-of-fit test rejects a centre that zigzags, and accepts a smooth one") {
  SearchSettings s;
  s.range_lo = 1e-6;
  s.range_hi = 0.1;
  s.max_runs = 1000;
  const double gravities[] = {1.0, 0.38, 0.16, 0.1, 0.05, 0.01};
  for (const bool smooth : {true, false}) {
    std::mt19937_64 rng(smooth ? 11 : 12);
    std::vector<JointPointInput> points;
    for (int i = 0; i < 6; ++i) {
      JointPointInput p;
      p.outer = gravities[i];
      // Smooth: a power law; zigzag: the same, shifted up and down by a factor 2.2 at alternate points.
      const double centre = std::log(1e-3) + 0.6 * std::log(p.outer) + (smooth ? 0.0 : (i % 2 == 0 ? 0.8 : -0.8));
      for (int r = 0; r < 80; ++r) {
        const double u = centre + (2 * uniform(rng) - 1) * 0.6;
        p.observations.push_back({std::exp(u), uniform(rng) < sigmoid((u - centre) / 0.2)});
      }
      p.runs_used = p.observations.size();
      points.push_back(p);
    }
    const JointRound round = plan_joint_round(s, points);
    REQUIRE(round.joint.fitted);
    CHECK(round.joint.lack_of_fit_dof == 7);
    INFO("smooth " << smooth << ": statistic " << round.joint.lack_of_fit_statistic << ", p "
                   << round.joint.lack_of_fit_p);
    if (smooth) {
      CHECK(round.joint.lack_of_fit_p > 0.05);
      CHECK(round.joint.accepted);
    } else {
      CHECK(round.joint.lack_of_fit_p < 1e-6);
      CHECK_FALSE(round.joint.accepted);
    }
  }
}

// Six gravities with `runs` runs each at values spread over centre +- 0.6, the centres a power
// law in g plus the given shifts (ln phi), width 0.2.
static std::vector<JointPointInput> shifted_points(const double (&shift)[6], int runs, std::uint64_t seed) {
  const double gravities[] = {1.0, 0.38, 0.16, 0.1, 0.05, 0.01};
  std::mt19937_64 rng(seed);
  std::vector<JointPointInput> points;
  for (int i = 0; i < 6; ++i) {
    JointPointInput p;
    p.outer = gravities[i];
    const double centre = std::log(1e-3) + 0.6 * std::log(p.outer) + shift[i];
    for (int r = 0; r < runs; ++r) {
      const double u = centre + (2 * uniform(rng) - 1) * 0.6;
      p.observations.push_back({std::exp(u), uniform(rng) < sigmoid((u - centre) / 0.2)});
    }
    p.runs_used = p.observations.size();
    points.push_back(p);
  }
  return points;
}

TEST_CASE("joint search: the pooled scatter tau is small on a smooth curve and large on a zigzag") {
  SearchSettings s;
  s.range_lo = 1e-6;
  s.range_hi = 0.1;
  s.max_runs = 1000;
  const double smooth[6] = {0, 0, 0, 0, 0, 0}, zigzag[6] = {0.8, -0.8, 0.8, -0.8, 0.8, -0.8};
  const JointRound a = plan_joint_round(s, shifted_points(smooth, 80, 21));
  const JointRound b = plan_joint_round(s, shifted_points(zigzag, 80, 22));
  INFO("tau smooth " << a.joint.tau << " +- " << a.joint.tau_sd << ", zigzag " << b.joint.tau << " +- " << b.joint.tau_sd);
  CHECK(a.joint.pooled_degree == 2);
  // 80 runs pin each centre to about 0.06 in ln phi: the smooth points' scatter is no more
  // than that, the zigzag's residuals about a quadratic are about 0.8.
  CHECK(a.joint.tau < 0.15);
  CHECK(b.joint.tau > 0.4);
  CHECK(b.joint.tau < 1.6);
}

TEST_CASE("joint search: pooling narrows a point's interval by its neighbours, and a point its own runs pull off the curve keeps its own centre") {
  SearchSettings s;
  s.range_lo = 1e-6;
  s.range_hi = 0.1;
  s.max_runs = 1000;
  // Five points on the curve with many runs, the fourth (0.1 G) with few; then the fourth shifted
  // off the curve by 1.5 in ln phi with many runs of its own.
  {
    const double none[6] = {0, 0, 0, 0, 0, 0};
    std::vector<JointPointInput> points = shifted_points(none, 120, 31);
    points[3].observations.resize(16);
    points[3].runs_used = 16;
    const JointRound round = plan_joint_round(s, points);
    REQUIRE(round.reported[3].from_joint);
    REQUIRE(round.reported[3].critical_lo);
    REQUIRE(round.reported[3].critical_hi);
    // 16 runs alone may not bound the interval inside the range (a wide transition is not yet
    // excluded): an absent end counts as an unbounded interval.
    const Assessment& own = round.per_point[3];
    const double own_ratio = own.critical_lo && own.critical_hi ? *own.critical_hi / *own.critical_lo : INFINITY;
    const double pooled_ratio = *round.reported[3].critical_hi / *round.reported[3].critical_lo;
    INFO("own interval factor " << own_ratio << ", pooled " << pooled_ratio);
    CHECK(pooled_ratio < 0.8 * own_ratio);
    const double truth = 1e-3 * std::pow(0.1, 0.6);
    CHECK(*round.reported[3].critical_lo <= truth);
    CHECK(truth <= *round.reported[3].critical_hi);
  }
  {
    const double off[6] = {0, 0, 0, 1.5, 0, 0};
    const JointRound round = plan_joint_round(s, shifted_points(off, 120, 32));
    REQUIRE(round.reported[3].from_joint);
    const Assessment& own = round.per_point[3];
    REQUIRE(own.critical);
    const ReportedInterval& r = round.reported[3];
    INFO("own centre " << *own.critical << ", pooled [" << *r.critical_lo << ", " << *r.critical_hi << "], tau "
                       << round.joint.tau);
    CHECK(*r.critical_lo <= *own.critical);
    CHECK(*own.critical <= *r.critical_hi);
    // ... and it does not drag its neighbours off the curve with it.
    const double truth2 = 1e-3 * std::pow(0.16, 0.6);
    CHECK(*round.reported[2].critical_lo <= truth2);
    CHECK(truth2 <= *round.reported[2].critical_hi);
  }
}

TEST_CASE("joint search: global rounds replay bit for bit from a journal in any order, first values off the range ends") {
  const SweepSpec spec = spec_of(R"(, "strategy": "joint")");
  const TaskSet outer = expand_tasks(spec);
  std::vector<json> journal;
  BoundaryPlan plan = plan_boundary(spec, outer, journal);
  REQUIRE(plan.joint.has_value());
  for (const PointSearch& p : plan.points) {
    REQUIRE(p.runs.size() == 4);
    for (const BoundaryRun& r : p.runs) CHECK((r.value > 1e-6 && r.value < 0.1));
  }
  for (int round = 0; round < 3 && !plan.complete(); ++round) {
    const std::vector<json> fresh = answer(spec, outer, plan);
    journal.insert(journal.end(), fresh.begin(), fresh.end());
    plan = plan_boundary(spec, outer, journal);
  }
  REQUIRE(plan.joint->fitted);
  std::vector<json> shuffled = journal;
  std::mt19937 rng(9);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  const BoundaryPlan again = plan_boundary(spec, outer, shuffled);
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    REQUIRE(again.points[p].runs.size() == plan.points[p].runs.size());
    for (std::size_t i = 0; i < plan.points[p].runs.size(); ++i) {
      CHECK(again.points[p].runs[i].value == plan.points[p].runs[i].value);
      CHECK(again.points[p].runs[i].task.id == plan.points[p].runs[i].task.id);
    }
  }
  const Eigen::VectorXd& a = plan.joint->fit.coefficients;
  const Eigen::VectorXd& b = again.joint->fit.coefficients;
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
  CHECK(std::memcmp(&plan.joint->lack_of_fit_statistic, &again.joint->lack_of_fit_statistic, sizeof(double)) == 0);
  // The status shows the joint model beside the points' own posteriors.
  const std::string status = boundary_status_text(spec, outer, plan, 0);
  CHECK(status.find("joint model (centre quadratic, ln width linear in ln gravity_G)") != std::string::npos);
  CHECK(status.find("lack of fit") != std::string::npos);
}

TEST_CASE("joint search: boundary.strategy is validated, and leaving it out hashes as before") {
  const SweepSpec plain = spec_of("");
  CHECK(plain.boundary->strategy == BoundaryStrategy::independent);
  CHECK_FALSE(plain.canonical["boundary"].contains("strategy"));
  CHECK(spec_of(R"(, "strategy": "independent")").hash == plain.hash);
  const SweepSpec joint = spec_of(R"(, "strategy": "joint")");
  CHECK(joint.boundary->strategy == BoundaryStrategy::joint);
  CHECK(joint.hash != plain.hash);
  CHECK(joint.canonical["boundary"]["strategy"] == "joint");
  const auto refused = [](const std::string& extra, const std::string& grid = "[1.0, 0.38, 0.16, 0.05]") {
    try {
      (void)spec_of(extra, grid);
    } catch (const clogmap::config::InputError& e) {
      return e.path() + ": " + error_reason(e);
    }
    return std::string("accepted");
  };
  CHECK(refused(R"(, "strategy": "jointly")") == R"(boundary.strategy: expected "independent" or "joint", got "jointly")");
  CHECK(refused(R"(, "strategy": 1)").rfind("boundary.strategy: expected", 0) == 0);
  CHECK(refused(R"(, "strategy": "joint")", "[1.0, 0.38]").rfind("boundary.strategy: joint needs >= 3 distinct", 0) == 0);
  CHECK(refused(R"(, "strategy": "joint")", R"([1.0, 0.38, 0.16], "material.friction": [0.3, 0.5])")
            .rfind("boundary.strategy: joint needs exactly one grid axis", 0) == 0);
  CHECK(refused(R"(, "strategy": "independent")", "[1.0, 0.38]") == "accepted");
}
