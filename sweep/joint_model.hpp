// A logistic boundary model whose centre and width vary smoothly along one outer coordinate,
// fitted by penalised maximum likelihood (Newton steps in Eigen): the clog probability of a run
// at search coordinate u (ln of the axis on a log scale) and outer coordinate v is
//
//   P(clog) = sigma(s (u - c(v)) / w(v) + logit p),  c(v) = sum_k a_k v^k,  ln w(v) = sum_k b_k v^k.
//
// Degree 0 in both is one point's own model (its centre and width); the joint search uses
// degree 2 for the centre and 1 for ln w. Weak Gaussian priors on the coefficients keep the fit
// finite when the data separate (every run below some value drained, every run above clogged),
// which early rounds often do. The model and its use are stated in docs/boundary.md.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace clogmap::sweep {

// Identical runs (same point, value and outcome) enter once with their count.
struct ModelDatum {
  double v = 0.0;  // outer coordinate, as the caller scales it
  double u = 0.0;  // search coordinate: ln(axis) on a log axis, the axis value on a linear one
  bool clogged = false;
  double count = 1.0;
};

struct ModelShape {
  int centre_degree = 2, width_degree = 1;
  int sign = 1;         // +1: clogs above the centre; -1: below
  double logit_p = 0.0; // logit of the target probability: c(v) is where P(clog) equals it
  std::size_t parameters() const { return static_cast<std::size_t>(centre_degree + width_degree + 2); }
};

// Independent Gaussian priors: a_0 ~ N(centre_mean, centre_sd^2), b_0 ~ N(ln_width_mean,
// ln_width_sd^2); the higher coefficients ~ N(0, slope_sd^2) (a_k) and N(0, ln_width_slope_sd^2) (b_k).
struct ModelPrior {
  double centre_mean = 0.0, centre_sd = 1.0;
  double centre_slope_sd = 1.0;
  double ln_width_mean = 0.0, ln_width_sd = 1.0;
  double ln_width_slope_sd = 1.0;
};

struct ModelFit {
  ModelShape shape;
  Eigen::VectorXd coefficients;  // a_0 .. a_dc, b_0 .. b_dw
  Eigen::MatrixXd covariance;    // inverse of minus the penalised log-likelihood's Hessian at the optimum
  double log_likelihood = 0.0;   // of the data alone (no prior), at the optimum
  bool converged = false;
  int iterations = 0;

  double centre(double v) const;
  double centre_variance(double v) const;
  double width(double v) const;  // w(v), in u units
  Eigen::VectorXd centre_basis(double v) const;  // d c(v) / d coefficients (zero on the b_k)
};

// The log-likelihood of the data plus the log prior (up to a constant), its gradient and its
// Hessian in the coefficients; the pieces the Newton solver uses, exposed for the tests.
double penalised_log_likelihood(const std::vector<ModelDatum>& data, const ModelShape& shape, const ModelPrior& prior,
                                const Eigen::VectorXd& coefficients, Eigen::VectorXd* gradient = nullptr,
                                Eigen::MatrixXd* hessian = nullptr, double* data_log_likelihood = nullptr);

// Newton's method from the prior's mean, each step damped until the objective rises (a
// Levenberg shift where the Hessian is not negative definite). Pure: same input, same bits.
ModelFit fit_model(const std::vector<ModelDatum>& data, const ModelShape& shape, const ModelPrior& prior);

// The fit of the sign (+1, -1) with the larger penalised likelihood (+1 on a tie).
ModelFit fit_model_either_sign(const std::vector<ModelDatum>& data, ModelShape shape, const ModelPrior& prior);

// P(chi^2_dof > x), from the regularised upper incomplete gamma function.
double chi_square_survival(double x, double dof);

}  // namespace clogmap::sweep
