#include "sweep/joint_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>
#include <utility>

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

std::vector<ModelDatum> data_of(const Coordinates& c, const std::vector<Observation>& observations, double v) {
  std::map<std::pair<double, bool>, double> counts;
  for (const Observation& o : observations) counts[{c.u_of(o.value), o.clogged}] += 1.0;
  std::vector<ModelDatum> out;
  for (const auto& [key, n] : counts) out.push_back({v, key.first, key.second, n});
  return out;
}

// A point's own posterior of its centre, summarised for the pooling: its grid and the mean and
// variance there (search units; a cell's own spread included).
struct Own {
  bool present = false;
  CentrePosterior grid;
  double mean = 0.0, var = 0.0;
};

Own own_of(CentrePosterior grid, bool present) {
  Own o;
  if (!present) return o;
  o.present = true;
  o.grid = std::move(grid);
  const std::vector<double>& u = o.grid.u;
  for (std::size_t j = 0; j < u.size(); ++j) o.mean += o.grid.mass[j] * u[j];
  for (std::size_t j = 0; j < u.size(); ++j) o.var += o.grid.mass[j] * (u[j] - o.mean) * (u[j] - o.mean);
  const double step = u.size() > 1 ? u[1] - u[0] : 0.0;
  o.var += step * step / 12;
  return o;
}

// The smooth curve of degree deg in v through the centres of the points in `use`, each
// weighted by 1 / (its own variance + tau^2), by weighted least squares (Eigen): the curve's
// value and variance at v0, and the restricted log-likelihood of those centres under it
// (which the tau posterior uses: it does not count the curve's coefficients as known).
struct Curve {
  double mean = 0.0, var = INFINITY, restricted_ll = 0.0;
};

Curve curve_through(const std::vector<double>& v, const std::vector<double>& mean, const std::vector<double>& var,
                    const std::vector<bool>& use, double tau2, int deg, double v0) {
  Curve out;
  std::vector<std::size_t> rows;
  for (std::size_t j = 0; j < v.size(); ++j)
    if (use[j]) rows.push_back(j);
  const Eigen::Index m = static_cast<Eigen::Index>(rows.size()), k = deg + 1;
  if (m < k) return out;
  Eigen::MatrixXd x(m, k);
  Eigen::VectorXd y(m), w(m);
  for (Eigen::Index r = 0; r < m; ++r) {
    const std::size_t j = rows[static_cast<std::size_t>(r)];
    for (Eigen::Index c = 0; c < k; ++c) x(r, c) = std::pow(v[j], static_cast<double>(c));
    y[r] = mean[j];
    w[r] = 1.0 / (var[j] + tau2);
  }
  const Eigen::MatrixXd a = x.transpose() * w.asDiagonal() * x;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) return out;
  const Eigen::VectorXd beta = ldlt.solve(x.transpose() * w.asDiagonal() * y);
  Eigen::VectorXd phi(k);
  for (Eigen::Index c = 0; c < k; ++c) phi[c] = std::pow(v0, static_cast<double>(c));
  out.mean = phi.dot(beta);
  out.var = phi.dot(ldlt.solve(phi));
  const Eigen::VectorXd r = y - x * beta;
  out.restricted_ll = 0.5 * (w.array().log().sum() - ldlt.vectorD().array().log().sum() - r.dot(w.asDiagonal() * r));
  return out;
}

// The tau grid (search units, as fractions of the range's span) and the prior's weight on each
// node: uniform in tau on [0, 0.2 span] (a scale prior that does not favour full pooling when
// few points say little about the scatter), the grid geometric so each node weighs tau d ln tau.
constexpr int kTaus = 25;
constexpr double kTauMin = 0.002, kTauMax = 0.2;

// Quantile q of a grid posterior (mass per cell, cells of one step centred on the nodes).
double grid_quantile(const std::vector<double>& u, const std::vector<double>& mass, double q) {
  const double step = u.size() > 1 ? u[1] - u[0] : 0.0;
  double below = 0.0;
  for (std::size_t j = 0; j < u.size(); ++j) {
    if (below + mass[j] >= q && mass[j] > 0) return u[j] - step / 2 + (q - below) / mass[j] * step;
    below += mass[j];
  }
  return u.back() + step / 2;
}

struct Pooled {
  bool present = false;
  std::vector<double> u, mass;
  double lo = 0.0, mid = 0.0, hi = 0.0, spread = 0.0;  // 2.5, 50, 97.5 % and the one-sigma half width
};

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

  std::vector<CentrePosterior> own_grid(n);
  for (std::size_t i = 0; i < n; ++i)
    out.per_point.push_back(assess(settings, points[i].observations, points[i].runs_used, &own_grid[i]));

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

  // Partial pooling. Each point's own centre posterior, summarised by its mean and variance,
  // and the posterior of tau over its grid from the restricted likelihood of those centres
  // about a smooth curve in v (degree at most 2, fewer where fewer points have runs).
  std::vector<Own> own(n);
  std::vector<double> own_mean(n, 0.0), own_var(n, 0.0);
  std::vector<bool> present(n, false);
  std::size_t n_present = 0;
  for (std::size_t i = 0; i < n; ++i) {
    own[i] = own_of(std::move(own_grid[i]), !points[i].observations.empty());
    present[i] = own[i].present;
    own_mean[i] = own[i].mean;
    own_var[i] = own[i].var;
    n_present += present[i] ? 1 : 0;
  }
  constexpr int max_degree = 2;
  std::vector<double> tau(kTaus), tau_weight(kTaus, 0.0);
  joint.pooled_critical.assign(n, std::nullopt);
  joint.pooled_lo.assign(n, std::nullopt);
  joint.pooled_hi.assign(n, std::nullopt);
  std::vector<Pooled> pooled(n);
  double tau2_mean = 0.0;
  if (n_present >= 2) {
    // Residual degrees of freedom for tau: the curve through all points leaves one at least.
    joint.pooled_degree = std::min(max_degree, static_cast<int>(n_present) - 2);
    double best = -INFINITY;
    std::vector<double> log_post(kTaus);
    for (int k = 0; k < kTaus; ++k) {
      tau[k] = coords.span() * kTauMin * std::pow(kTauMax / kTauMin, static_cast<double>(k) / (kTaus - 1));
      const Curve c = curve_through(v, own_mean, own_var, present, tau[k] * tau[k], joint.pooled_degree, 0.0);
      log_post[k] = c.restricted_ll + std::log(tau[k]);
      best = std::max(best, log_post[k]);
    }
    double total = 0.0;
    for (int k = 0; k < kTaus; ++k) total += tau_weight[k] = std::exp(log_post[k] - best);
    double t1 = 0.0, t2 = 0.0;
    for (int k = 0; k < kTaus; ++k) {
      tau_weight[k] /= total;
      t1 += tau_weight[k] * tau[k];
      t2 += tau_weight[k] * tau[k] * tau[k];
    }
    joint.tau = t1;
    joint.tau_sd = std::sqrt(std::max(0.0, t2 - t1 * t1));
    tau2_mean = t2;
    // Each point: its own density on a grid over where both it and what the others imply
    // (a normal mixture over tau) have mass, times that mixture.
    for (std::size_t i = 0; i < n; ++i) {
      if (!present[i]) continue;
      std::vector<bool> others = present;
      others[i] = false;
      const int deg = std::min(joint.pooled_degree, static_cast<int>(n_present) - 2);
      std::vector<double> mu(kTaus, 0.0), sd(kTaus, 0.0);
      double lo = INFINITY, hi = -INFINITY;
      for (int k = 0; k < kTaus; ++k) {
        const Curve c = curve_through(v, own_mean, own_var, others, tau[k] * tau[k], deg, v[i]);
        if (!std::isfinite(c.var)) {
          sd[k] = INFINITY;  // no curve through the others at this tau: the node says nothing
          continue;
        }
        mu[k] = c.mean;
        sd[k] = std::sqrt(c.var + tau[k] * tau[k]);
        if (tau_weight[k] > 1e-12) {
          lo = std::min(lo, mu[k] - 8 * sd[k]);
          hi = std::max(hi, mu[k] + 8 * sd[k]);
        }
      }
      lo = std::max(lo, own[i].grid.u.front());
      hi = std::min(hi, own[i].grid.u.back());
      if (!(lo < hi)) continue;  // the others' curve and the point's own runs do not overlap: its own stands
      Pooled& pl = pooled[i];
      constexpr int kCells = 241;
      for (int j = 0; j < kCells; ++j) pl.u.push_back(lo + (hi - lo) * static_cast<double>(j) / (kCells - 1));
      // The own density between its grid's nodes by linear interpolation of its logarithm
      // (smooth: a sum of log-sigmoids over the runs), so a pooled posterior narrower than the
      // own grid's cells is still resolved.
      const std::vector<double>& gu = own[i].grid.u;
      const std::vector<double>& gm = own[i].grid.mass;
      const double gstep = gu.size() > 1 ? gu[1] - gu[0] : 1.0;
      pl.mass.assign(kCells, 0.0);
      for (int j = 0; j < kCells; ++j) {
        const double k = std::clamp((pl.u[j] - gu.front()) / gstep, 0.0, static_cast<double>(gu.size() - 1));
        const std::size_t at = std::min(static_cast<std::size_t>(k), gu.size() - 2);  // the fine grid has 201 nodes
        const double f = k - static_cast<double>(at);
        const double a = gm[at], b = gm[at + 1];
        pl.mass[j] = a > 0 && b > 0 ? std::exp((1 - f) * std::log(a) + f * std::log(b)) : (1 - f) * a + f * b;
      }
      double total_mass = 0.0;
      for (int j = 0; j < kCells; ++j) {
        double prior_density = 0.0;
        for (int k = 0; k < kTaus; ++k) {
          if (!std::isfinite(sd[k]) || tau_weight[k] <= 1e-12) continue;
          const double z = (pl.u[j] - mu[k]) / sd[k];
          prior_density += tau_weight[k] * std::exp(-0.5 * z * z) / sd[k];
        }
        pl.mass[j] *= prior_density;
        total_mass += pl.mass[j];
      }
      if (!(total_mass > 0)) continue;
      for (double& m : pl.mass) m /= total_mass;
      pl.present = true;
      const double tail = (1.0 - 0.95) / 2;
      pl.lo = grid_quantile(pl.u, pl.mass, tail);
      pl.mid = grid_quantile(pl.u, pl.mass, 0.5);
      pl.hi = grid_quantile(pl.u, pl.mass, 1.0 - tail);
      pl.spread = (grid_quantile(pl.u, pl.mass, 0.8413) - grid_quantile(pl.u, pl.mass, 0.1587)) / 2;
      const auto inside = [&](double u) { return u >= coords.u_lo && u <= coords.u_hi; };
      if (inside(pl.mid)) joint.pooled_critical[i] = coords.x_of(pl.mid);
      if (inside(pl.lo)) joint.pooled_lo[i] = coords.x_of(pl.lo);
      if (inside(pl.hi)) joint.pooled_hi[i] = coords.x_of(pl.hi);
    }
  }

  // What each point reports, and whether the search may stop: as soon as every reported
  // interval is within relative_precision. Stopping at the first narrow enough interval picks
  // the ones narrow by luck (the independent search covers 91 % on the replay's truths); the
  // pooled intervals, a mixture over tau's posterior, have heavier tails and covered 92 % there
  // without a margin, while a stop 5 % narrower than asked cost 18 % more core-hours for no
  // measurable gain in coverage on 20 replays (bench/HISTORY.md 20).
  const auto narrow_enough = [&](double lo, double hi, double mid) {
    return settings.scale == AxisScale::log ? hi / lo <= 1.0 + settings.relative_precision
                                            : hi - lo <= settings.relative_precision * std::fabs(mid);
  };
  const std::size_t budget = static_cast<std::size_t>(settings.max_runs);
  const std::size_t batch = static_cast<std::size_t>(settings.batch);
  std::vector<bool> finished(n), served(n);
  out.stopped = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Assessment& a = out.per_point[i];
    ReportedInterval r{a.critical, a.critical_lo, a.critical_hi, false,
                       a.critical && a.critical_lo && a.critical_hi && narrow_enough(*a.critical_lo, *a.critical_hi, *a.critical)};
    // The pooled posterior stands in once the point has a full round of its own: before that
    // it would be the neighbours' extrapolation alone.
    served[i] = pooled[i].present && points[i].observations.size() >= batch && a.stop != StopReason::outside_range;
    if (served[i]) {
      const auto& c = joint.pooled_critical[i];
      const auto& lo = joint.pooled_lo[i];
      const auto& hi = joint.pooled_hi[i];
      r = {c, lo, hi, true, c && lo && hi && narrow_enough(*lo, *hi, *c)};
    }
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
  std::size_t to_place = 0;
  for (std::size_t i = 0; i < n; ++i) {
    room[i] = budget > points[i].runs_used ? budget - points[i].runs_used : 0;
    seconds[i] = std::max(points[i].seconds_per_run, 1e-9);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (finished[i]) continue;
    if (served[i]) {
      to_place += batch;  // placed below, with the pooled model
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
      if (next.empty() && room[i] > 0 && !out.per_point[i].next_values.empty())
        next.push_back(out.per_point[i].next_values.front());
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
  if (to_place == 0) return out;
  for (std::size_t i = 0; i < n; ++i) room[i] -= std::min(room[i], out.next_values[i].size());

  // The pooled points' runs, one at a time, where an expected core-second shrinks the pooled
  // intervals still too wide most: a Gaussian surrogate of each point's pooled variance,
  // 1 / (1 / own + 1 / (what the others imply)), at tau^2's posterior mean, each run adding its
  // expected Fisher information about its point's centre (sigma'(z) / w^2, averaged over where
  // the run lands about the true centre by the probit approximation). A cheap point's runs
  // thus count for an expensive neighbour's interval, through the curve. The surrogate's
  // variance is scaled to the grid posterior's at each point, so its target is the real one.
  const int surrogate_degree = std::min(joint.pooled_degree, static_cast<int>(n_present) - 2);
  const auto surrogate = [&](const std::vector<double>& var, std::size_t i) {
    std::vector<bool> others = present;
    others[i] = false;
    const Curve c = curve_through(v, own_mean, var, others, tau2_mean, surrogate_degree, v[i]);
    const double prior_var = std::isfinite(c.var) ? c.var + tau2_mean : INFINITY;
    return 1.0 / (1.0 / var[i] + 1.0 / prior_var);
  };
  std::vector<double> target(n, 0.0), width(n, 0.0);
  // Runs spread over sqrt(sd^2 + (alpha w)^2) about the pooled median: alpha = 1 as the point's
  // own rule does; 0.5 (runs nearer the centre) and 1.5 cost 30 % and 15 % more core-hours.
  constexpr double alpha = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!served[i]) continue;
    const double half = settings.scale == AxisScale::log ? std::log1p(settings.relative_precision) / 2
                                                         : settings.relative_precision * std::fabs(pooled[i].mid) / 2;
    const double actual = (pooled[i].hi - pooled[i].lo) / 2;
    target[i] = surrogate(own_var, i) * (half / actual) * (half / actual);
    width[i] = std::max(own[i].grid.width, 1e-6 * coords.span());
  }
  const auto excess = [&](const std::vector<double>& var) {
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (served[i] && !finished[i]) sum += std::max(0.0, 0.5 * std::log(surrogate(var, i) / target[i]));
    return sum;
  };
  std::vector<double> var = own_var;
  std::vector<std::size_t> assigned(n, 0);
  for (std::size_t r = 0; r < to_place; ++r) {
    const double now = excess(var);
    double best = 0.0;
    std::size_t best_i = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (!served[i] || assigned[i] >= room[i]) continue;
      const double w2 = width[i] * width[i];
      const double spread2 = 2 * surrogate(var, i) + alpha * alpha * w2;
      const double info = 0.25 / (w2 * std::sqrt(1.0 + kPi * spread2 / (8 * w2)));
      std::vector<double> trial = var;
      trial[i] = 1.0 / (1.0 / var[i] + info);
      const double gain = (now - excess(trial)) / seconds[i];
      if (gain > best) {
        best = gain;
        best_i = i;
      }
    }
    if (best_i == n) {
      // No run shrinks the surrogate's excess (it deems every interval narrow enough while
      // the grid's are not): the widest unfinished interval, relative to its target, gets it.
      double most = -INFINITY;
      for (std::size_t i = 0; i < n; ++i) {
        if (!served[i] || finished[i] || assigned[i] >= room[i]) continue;
        const double ratio = (pooled[i].hi - pooled[i].lo) / std::sqrt(target[i]);
        if (ratio > most) most = ratio, best_i = i;
      }
      if (best_i == n) break;
    }
    const double w2 = width[best_i] * width[best_i];
    const double spread2 = 2 * surrogate(var, best_i) + alpha * alpha * w2;
    var[best_i] = 1.0 / (1.0 / var[best_i] + 0.25 / (w2 * std::sqrt(1.0 + kPi * spread2 / (8 * w2))));
    ++assigned[best_i];
  }
  // A point's runs at the pooled posterior's quantiles (k + 1/2) / runs, spread about its
  // median from its one-sigma half width to sqrt(that^2 + width^2), as the point's own rule
  // spreads them about its own posterior: runs across the transition pin the centre and width.
  for (std::size_t i = 0; i < n; ++i) {
    if (assigned[i] == 0) continue;
    const Pooled& pl = pooled[i];
    const double widen = pl.spread > 0 ? std::sqrt(pl.spread * pl.spread + alpha * alpha * width[i] * width[i]) / pl.spread : 1.0;
    for (std::size_t k = 0; k < assigned[i]; ++k) {
      const double q = (static_cast<double>(k) + 0.5) / static_cast<double>(assigned[i]);
      const double u = pl.mid + (grid_quantile(pl.u, pl.mass, q) - pl.mid) * widen;
      double x = u <= coords.u_lo ? settings.range_lo : u >= coords.u_hi ? settings.range_hi : round_significant(coords.x_of(u));
      out.next_values[i].push_back(std::clamp(x, settings.range_lo, settings.range_hi));
    }
  }
  return out;
}

}  // namespace clogmap::sweep
