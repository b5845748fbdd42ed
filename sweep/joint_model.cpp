#include "sweep/joint_model.hpp"

#include <algorithm>
#include <cmath>

namespace clogmap::sweep {
namespace {

constexpr int kMaxIterations = 200;
constexpr double kStepTolerance = 1e-10;

double sigmoid(double z) { return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z)); }
double log_sigmoid(double z) { return z >= 0 ? -std::log1p(std::exp(-z)) : z - std::log1p(std::exp(z)); }

Eigen::VectorXd powers(double v, int degree) {
  Eigen::VectorXd out(degree + 1);
  double x = 1.0;
  for (int k = 0; k <= degree; ++k) {
    out[k] = x;
    x *= v;
  }
  return out;
}

// Q(a, x) by the series of P (x < a + 1) or Lentz's continued fraction of Q (Numerical
// Recipes 6.2): both converge to double precision within a few hundred terms for the degrees of
// freedom a search has.
double upper_gamma_regularised(double a, double x) {
  if (x <= 0) return 1.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000 && std::fabs(term) > 1e-17 * std::fabs(sum); ++n) {
      term *= x / (a + n);
      sum += term;
    }
    return std::max(0.0, 1.0 - sum * std::exp(log_prefix));
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int n = 1; n < 1000; ++n) {
    const double an = -n * (n - a);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1) < 1e-16) break;
  }
  return std::exp(log_prefix) * h;
}

}  // namespace

Eigen::VectorXd ModelFit::centre_basis(double v) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(shape.parameters()));
  g.head(shape.centre_degree + 1) = powers(v, shape.centre_degree);
  return g;
}

double ModelFit::centre(double v) const { return centre_basis(v).dot(coefficients); }

double ModelFit::centre_variance(double v) const {
  const Eigen::VectorXd g = centre_basis(v);
  return g.dot(covariance * g);
}

double ModelFit::width(double v) const {
  return std::exp(powers(v, shape.width_degree).dot(coefficients.tail(shape.width_degree + 1)));
}

double penalised_log_likelihood(const std::vector<ModelDatum>& data, const ModelShape& shape, const ModelPrior& prior,
                                const Eigen::VectorXd& theta, Eigen::VectorXd* gradient, Eigen::MatrixXd* hessian,
                                double* data_log_likelihood) {
  const int nc = shape.centre_degree + 1, nw = shape.width_degree + 1, n = nc + nw;
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n, n);
  double ll = 0.0;
  const double s = shape.sign;
  for (const ModelDatum& d : data) {
    const Eigen::VectorXd gc = powers(d.v, shape.centre_degree), gw = powers(d.v, shape.width_degree);
    const double c = gc.dot(theta.head(nc)), w = std::exp(gw.dot(theta.tail(nw)));
    const double excess = s * (d.u - c) / w;  // z - logit p
    const double z = excess + shape.logit_p;
    ll += d.count * log_sigmoid(d.clogged ? z : -z);
    const double r = d.count * ((d.clogged ? 1.0 : 0.0) - sigmoid(z));  // d ll / d z
    const double q = d.count * sigmoid(z) * sigmoid(-z);                // -d^2 ll / d z^2
    Eigen::VectorXd dz(n);
    dz.head(nc) = -(s / w) * gc;
    dz.tail(nw) = -excess * gw;
    grad += r * dz;
    hess -= q * dz * dz.transpose();
    // Second derivatives of z itself: d^2 z / da db = (s / w) gc gw', d^2 z / db^2 = (z - logit p) gw gw'.
    const Eigen::MatrixXd cross = (r * s / w) * gc * gw.transpose();
    hess.block(0, nc, nc, nw) += cross;
    hess.block(nc, 0, nw, nc) += cross.transpose();
    hess.block(nc, nc, nw, nw) += (r * excess) * gw * gw.transpose();
  }
  if (data_log_likelihood != nullptr) *data_log_likelihood = ll;
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(n), sd(n);
  mean[0] = prior.centre_mean;
  mean[nc] = prior.ln_width_mean;
  for (int k = 0; k < nc; ++k) sd[k] = k == 0 ? prior.centre_sd : prior.centre_slope_sd;
  for (int k = 0; k < nw; ++k) sd[nc + k] = k == 0 ? prior.ln_width_sd : prior.ln_width_slope_sd;
  double penalised = ll;
  for (int k = 0; k < n; ++k) {
    const double e = (theta[k] - mean[k]) / sd[k];
    penalised -= 0.5 * e * e;
    grad[k] -= e / sd[k];
    hess(k, k) -= 1.0 / (sd[k] * sd[k]);
  }
  if (gradient != nullptr) *gradient = grad;
  if (hessian != nullptr) *hessian = hess;
  return penalised;
}

ModelFit fit_model(const std::vector<ModelDatum>& data, const ModelShape& shape, const ModelPrior& prior) {
  ModelFit fit;
  fit.shape = shape;
  const int nc = shape.centre_degree + 1, n = static_cast<int>(shape.parameters());
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(n);
  theta[0] = prior.centre_mean;
  theta[nc] = prior.ln_width_mean;
  Eigen::VectorXd grad;
  Eigen::MatrixXd hess;
  double value = penalised_log_likelihood(data, shape, prior, theta, &grad, &hess);
  for (fit.iterations = 0; fit.iterations < kMaxIterations; ++fit.iterations) {
    // Newton's step on -f when its Hessian is positive definite, else shifted towards
    // gradient ascent until it is; then halved until f rises.
    Eigen::MatrixXd a = -hess;
    double shift = 0.0;
    Eigen::LLT<Eigen::MatrixXd> llt(a);
    while (llt.info() != Eigen::Success) {
      shift = shift == 0.0 ? 1e-6 * (1.0 + a.diagonal().cwiseAbs().maxCoeff()) : 10 * shift;
      llt.compute(a + shift * Eigen::MatrixXd::Identity(n, n));
    }
    const Eigen::VectorXd step = llt.solve(grad);
    double scale = 1.0, trial_value = value;
    Eigen::VectorXd trial;
    for (int halving = 0; halving < 60; ++halving, scale /= 2) {
      trial = theta + scale * step;
      trial_value = penalised_log_likelihood(data, shape, prior, trial);
      if (trial_value >= value) break;
    }
    if (!(trial_value >= value)) break;  // no ascent along the step: at the optimum to rounding
    const double moved = (scale * step).cwiseAbs().maxCoeff();
    theta = trial;
    value = penalised_log_likelihood(data, shape, prior, theta, &grad, &hess);
    if (moved < kStepTolerance) {
      fit.converged = true;
      break;
    }
  }
  fit.coefficients = theta;
  penalised_log_likelihood(data, shape, prior, theta, &grad, &hess, &fit.log_likelihood);
  Eigen::LLT<Eigen::MatrixXd> llt(-hess);
  fit.converged = fit.converged && llt.info() == Eigen::Success;
  fit.covariance = llt.info() == Eigen::Success ? Eigen::MatrixXd(llt.solve(Eigen::MatrixXd::Identity(n, n)))
                                                : Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n) * INFINITY);
  return fit;
}

ModelFit fit_model_either_sign(const std::vector<ModelDatum>& data, ModelShape shape, const ModelPrior& prior) {
  shape.sign = 1;
  ModelFit up = fit_model(data, shape, prior);
  shape.sign = -1;
  ModelFit down = fit_model(data, shape, prior);
  const double f_up = penalised_log_likelihood(data, up.shape, prior, up.coefficients);
  const double f_down = penalised_log_likelihood(data, down.shape, prior, down.coefficients);
  return f_down > f_up ? down : up;
}

double chi_square_survival(double x, double dof) {
  if (!(dof > 0)) return 1.0;
  return std::clamp(upper_gamma_regularised(dof / 2, x / 2), 0.0, 1.0);
}

}  // namespace clogmap::sweep
