#include "sweep/joint_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>

namespace clogmap::sweep {
namespace {

constexpr double kZ95 = 1.959963984540054;
constexpr double kPi = 3.141592653589793;
constexpr int kSignificantDigits = 6;
// Candidate values at the centre estimate + these multiples of sqrt(width^2 + se^2): from the
// transition's flanks (where runs pin the width) out to where a broad posterior still has mass.
constexpr double kOffsets[] = {-2.0, -1.5, -1.0, -0.6, -0.3, 0.0, 0.3, 0.6, 1.0, 1.5, 2.0};

struct Coordinates {
  bool log;
  double u_lo, u_hi;
  double u_of(double x) const { return log ? std::log(x) : x; }
  double x_of(double u) const { return log ? std::exp(u) : u; }
  double span() const { return u_hi - u_lo; }
};

Coordinates coordinates_of(const SearchSettings& s) {
  const bool log = s.scale == AxisScale::log;
  return {log, log ? std::log(s.range_lo) : s.range_lo, log ? std::log(s.range_hi) : s.range_hi};
}

// As weak as the per-point search's priors (sweep/boundary_stats.cpp): the centre anywhere in
// about the range, the width log-normal over the span from 0.002 to 1 of the range.
ModelPrior default_prior(const Coordinates& c) {
  ModelPrior p;
  p.centre_mean = (c.u_lo + c.u_hi) / 2;
  p.centre_sd = c.span() / 2;
  p.centre_slope_sd = c.span() / 2;
  p.ln_width_mean = std::log(std::sqrt(0.002) * c.span());
  p.ln_width_sd = std::log(500.0) / 4;
  p.ln_width_slope_sd = 1.0;
  return p;
}

double round_significant(double x) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", kSignificantDigits, x);
  return std::strtod(text, nullptr);
}

double sigmoid(double z) { return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z)); }

std::vector<ModelDatum> data_of(const Coordinates& c, const std::vector<Observation>& observations, double v) {
  std::map<std::pair<double, bool>, double> counts;
  for (const Observation& o : observations) counts[{c.u_of(o.value), o.clogged}] += 1.0;
  std::vector<ModelDatum> out;
  for (const auto& [key, n] : counts) out.push_back({v, key.first, key.second, n});
  return out;
}

bool precise(const SearchSettings& s, double lo, double hi, double mid) {
  return s.scale == AxisScale::log ? hi / lo <= 1.0 + s.relative_precision
                                   : hi - lo <= s.relative_precision * std::fabs(mid);
}

// One point's candidate runs for the greedy placement: values (axis units) and, for each, the
// gradient of z in the coefficients of the model in use and the expected Fisher weight.
struct Candidate {
  double value;
  Eigen::VectorXd dz;
  double weight;
};

// The expected information of a run at u about the model, with the centre still uncertain
// (sd se): sigma'(z) averaged over the centre's spread, by the probit approximation
// sigma(z) ~ Phi(z sqrt(pi / 8)), which stretches z by kappa = sqrt(1 + pi se^2 / (8 w^2)).
std::vector<Candidate> candidates(const SearchSettings& settings, const Coordinates& c, const ModelFit& fit, double v,
                                  double centre, double se, double width) {
  std::vector<Candidate> out;
  const double spread = std::sqrt(width * width + se * se);
  const double kappa = std::sqrt(1.0 + kPi * se * se / (8 * width * width));
  const int nc = fit.shape.centre_degree + 1, nw = fit.shape.width_degree + 1;
  Eigen::VectorXd gc(nc), gw(nw);
  for (int k = 0; k < nc; ++k) gc[k] = std::pow(v, k);
  for (int k = 0; k < nw; ++k) gw[k] = std::pow(v, k);
  for (const double k : kOffsets) {
    double x = std::clamp(centre + k * spread, c.u_lo, c.u_hi);
    x = x <= c.u_lo ? settings.range_lo : x >= c.u_hi ? settings.range_hi : round_significant(c.x_of(x));
    x = std::clamp(x, settings.range_lo, settings.range_hi);
    bool seen = false;
    for (const Candidate& o : out) seen = seen || o.value == x;
    if (seen) continue;
    const double excess = fit.shape.sign * (c.u_of(x) - centre) / width;
    const double z = (excess + fit.shape.logit_p) / kappa;
    Eigen::VectorXd dz(nc + nw);
    dz.head(nc) = -(fit.shape.sign / width) * gc;
    dz.tail(nw) = -excess * gw;
    out.push_back({x, dz, sigmoid(z) * sigmoid(-z) / kappa});
  }
  return out;
}

// Greedy: each run goes where it shrinks the variance of the target centre most per expected
// core-second; the covariance is updated after each pick (rank one), so picks spread out as a
// value's information saturates. target(cov) names the centre to shrink: its basis vector.
template <class Target>
void place(const std::vector<std::vector<Candidate>>& options, const std::vector<double>& seconds,
           std::vector<std::size_t> room, std::size_t runs, Eigen::MatrixXd cov, const Target& target,
           std::vector<std::vector<double>>& next) {
  for (std::size_t r = 0; r < runs; ++r) {
    const Eigen::VectorXd g = target(cov);
    double best = -1.0;
    std::size_t best_p = 0, best_k = 0;
    for (std::size_t p = 0; p < options.size(); ++p) {
      if (room[p] == 0) continue;
      for (std::size_t k = 0; k < options[p].size(); ++k) {
        const Candidate& o = options[p][k];
        const Eigen::VectorXd a = cov * o.dz;
        const double along = g.dot(a);
        const double gain = o.weight * along * along / (1.0 + o.weight * o.dz.dot(a)) / seconds[p];
        if (gain > best) {
          best = gain;
          best_p = p;
          best_k = k;
        }
      }
    }
    if (best < 0) return;  // every point's budget spent
    const Candidate& o = options[best_p][best_k];
    const Eigen::VectorXd a = cov * o.dz;
    cov -= (o.weight / (1.0 + o.weight * o.dz.dot(a))) * a * a.transpose();
    next[best_p].push_back(o.value);
    --room[best_p];
  }
}

}  // namespace

JointRound plan_joint_round(const SearchSettings& settings, const std::vector<JointPointInput>& points) {
  const Coordinates coords = coordinates_of(settings);
  const ModelPrior prior = default_prior(coords);
  const double logit_p = std::log(settings.probability / (1.0 - settings.probability));
  const std::size_t n = points.size();
  JointRound out;
  JointSummary& joint = out.joint;

  double v_min = INFINITY, v_max = -INFINITY;
  for (const JointPointInput& p : points) {
    v_min = std::min(v_min, std::log(p.outer));
    v_max = std::max(v_max, std::log(p.outer));
  }
  joint.v_mid = (v_min + v_max) / 2;
  joint.v_half = v_max > v_min ? (v_max - v_min) / 2 : 1.0;
  std::vector<double> v(n);
  std::vector<std::vector<ModelDatum>> data(n);
  std::vector<ModelDatum> all;
  std::size_t with_data = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v[i] = (std::log(points[i].outer) - joint.v_mid) / joint.v_half;
    data[i] = data_of(coords, points[i].observations, v[i]);
    all.insert(all.end(), data[i].begin(), data[i].end());
    with_data += data[i].empty() ? 0 : 1;
  }

  for (std::size_t i = 0; i < n; ++i) out.per_point.push_back(assess(settings, points[i].observations, points[i].runs_used));

  // The joint model and its lack-of-fit test against every point fitted alone.
  joint.critical.assign(n, std::nullopt);
  joint.critical_lo.assign(n, std::nullopt);
  joint.critical_hi.assign(n, std::nullopt);
  joint.width.assign(n, 0.0);
  if (with_data >= 3) {
    joint.fitted = true;
    joint.fit = fit_model_either_sign(all, {2, 1, 1, logit_p}, prior);
    double alone = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (!data[i].empty()) alone += fit_model(data[i], {0, 0, joint.fit.shape.sign, logit_p}, prior).log_likelihood;
    joint.lack_of_fit_statistic = std::max(0.0, 2 * (alone - joint.fit.log_likelihood));
    joint.lack_of_fit_dof = static_cast<double>(2 * with_data) - static_cast<double>(joint.fit.shape.parameters());
    joint.lack_of_fit_p = chi_square_survival(joint.lack_of_fit_statistic, joint.lack_of_fit_dof);
    joint.accepted = joint.fit.converged && joint.lack_of_fit_p >= kJointAcceptP;
    // How far the points' own centres scatter about the curve beyond their own errors: the
    // curve's miss at a point, which no run elsewhere can shrink, is added to its variance
    // (moments: tau^2 = mean(residual^2 - own variance), at least 0).
    double excess = 0.0;
    std::size_t measured = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Assessment& a = out.per_point[i];
      if (!a.critical || !a.critical_lo || !a.critical_hi) continue;
      const double own = (coords.u_of(*a.critical_hi) - coords.u_of(*a.critical_lo)) / (2 * kZ95);
      const double miss = coords.u_of(*a.critical) - joint.fit.centre(v[i]);
      excess += miss * miss - own * own;
      ++measured;
    }
    joint.discrepancy_variance = measured > 0 ? std::max(0.0, excess / static_cast<double>(measured)) : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double c = joint.fit.centre(v[i]);
      const double half = kZ95 * std::sqrt(joint.fit.centre_variance(v[i]) + joint.discrepancy_variance);
      const auto inside = [&](double u) { return u >= coords.u_lo && u <= coords.u_hi; };
      if (inside(c)) joint.critical[i] = coords.x_of(c);
      if (inside(c - half)) joint.critical_lo[i] = coords.x_of(c - half);
      if (inside(c + half)) joint.critical_hi[i] = coords.x_of(c + half);
      joint.width[i] = joint.fit.width(v[i]);
    }
  }

  // What each point reports, and whether the search may stop.
  const std::size_t budget = static_cast<std::size_t>(settings.max_runs);
  std::vector<bool> finished(n), usable(n);
  out.stopped = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Assessment& a = out.per_point[i];
    ReportedInterval r{a.critical, a.critical_lo, a.critical_hi, false, a.stop == StopReason::converged};
    // The joint interval stands in only for a point with runs of its own (a full round), and
    // only where it agrees with them (its centre inside the point's own interval): elsewhere it
    // would be the model's extrapolation, or a smooth curve through a point it misses.
    usable[i] = joint.accepted && points[i].observations.size() >= static_cast<std::size_t>(settings.batch) &&
                joint.critical[i] && joint.critical_lo[i] && joint.critical_hi[i] && a.critical_lo && a.critical_hi &&
                *a.critical_lo <= *joint.critical[i] && *joint.critical[i] <= *a.critical_hi;
    if (!r.converged && usable[i])
      r = {joint.critical[i], joint.critical_lo[i], joint.critical_hi[i], true,
           precise(settings, *joint.critical_lo[i], *joint.critical_hi[i], *joint.critical[i])};
    finished[i] = r.converged || a.stop == StopReason::outside_range || points[i].runs_used >= budget;
    out.stopped = out.stopped && finished[i];
    out.reported.push_back(r);
  }
  for (std::size_t i = 0; i < n; ++i) {
    StopReason s = StopReason::searching;
    if (out.stopped)
      s = out.reported[i].converged                           ? StopReason::converged
          : out.per_point[i].stop == StopReason::outside_range ? StopReason::outside_range
                                                               : StopReason::budget;
    out.stop.push_back(s);
  }
  out.next_values.assign(n, {});
  if (out.stopped) return out;

  std::vector<std::size_t> room(n);
  std::vector<double> seconds(n);
  std::size_t pooled = 0;
  for (std::size_t i = 0; i < n; ++i) {
    room[i] = budget > points[i].runs_used ? budget - points[i].runs_used : 0;
    seconds[i] = std::max(points[i].seconds_per_run, 1e-9);
  }
  const std::size_t batch = static_cast<std::size_t>(settings.batch);
  for (std::size_t i = 0; i < n; ++i) {
    if (finished[i]) continue;
    if (usable[i]) {
      pooled += batch;  // placed below, with the joint model
      continue;
    }
    std::vector<double>& next = out.next_values[i];
    if (!points[i].observations.empty()) {
      // The point's own rule (sweep/boundary_stats.cpp), less the range ends it has already
      // run at: a second run there says what the first did.
      for (const double x : out.per_point[i].next_values) {
        bool known_end = false;
        if (x == settings.range_lo || x == settings.range_hi)
          for (const Observation& o : points[i].observations) known_end = known_end || o.value == x;
        if (!known_end && next.size() < room[i]) next.push_back(x);
      }
      if (next.empty() && room[i] > 0) next.push_back(out.per_point[i].next_values.front());
      continue;
    }
    // No run here yet: from the joint fit through the neighbours' runs where there is one, else
    // spread inside the range (never at its ends), at the batch's quantiles (k + 1/2) / batch of
    // the expected centre (logistic quantiles scaled by sqrt(3) / pi to unit variance).
    for (std::size_t k = 0; k < std::min(batch, room[i]); ++k) {
      const double q = (static_cast<double>(k) + 0.5) / static_cast<double>(batch);
      double u = coords.u_lo + q * coords.span();
      if (joint.fitted) {
        const double spread = std::hypot(joint.fit.width(v[i]), std::sqrt(joint.fit.centre_variance(v[i])));
        u = joint.fit.centre(v[i]) + std::log(q / (1 - q)) * std::sqrt(3.0) / kPi * spread;
      }
      double x = u <= coords.u_lo ? settings.range_lo : u >= coords.u_hi ? settings.range_hi : round_significant(coords.x_of(u));
      next.push_back(std::clamp(x, settings.range_lo, settings.range_hi));
    }
  }
  if (pooled == 0) return out;
  for (std::size_t i = 0; i < n; ++i) room[i] -= std::min(room[i], out.next_values[i].size());

  // The points the joint model serves: their runs go wherever a core-second shrinks the widest
  // of their centres most (a cheap neighbour's runs inform it through the model).
  std::vector<std::vector<Candidate>> options(n);
  for (std::size_t i = 0; i < n; ++i)
    options[i] = candidates(settings, coords, joint.fit, v[i], joint.fit.centre(v[i]),
                            std::sqrt(joint.fit.centre_variance(v[i])), joint.fit.width(v[i]));
  const auto widest = [&](const Eigen::MatrixXd& cov) {
    double most = -1.0;
    Eigen::VectorXd g;
    for (std::size_t i = 0; i < n; ++i) {
      if (finished[i] || !usable[i]) continue;
      const Eigen::VectorXd b = joint.fit.centre_basis(v[i]);
      const double var = b.dot(cov * b);
      if (var > most) {
        most = var;
        g = b;
      }
    }
    return g;
  };
  place(options, seconds, room, pooled, joint.fit.covariance, widest, out.next_values);
  return out;
}

}  // namespace clogmap::sweep
