#include "engine/damping.hpp"

#include <cmath>
#include <stdexcept>

namespace clogmap::engine {
namespace {

struct State {
  double x, v;
};

// x^p for the two exponents used, without pow(): the root-finder calls this ~10^7 times.
double power(double x, double p) {
  const double root = std::sqrt(x);
  return p == 0.5 ? root : p == 0.25 ? std::sqrt(root) : std::pow(x, p);
}

State derivative(const State& s, double c, double p) {
  const double x = s.x > 0 ? s.x : 0.0;
  return {s.v, -x * std::sqrt(x) - c * power(x, p) * s.v};
}

// Root of e(c) = target on [0, c_hi]; e decreases monotonically with c.
template <typename F>
double bisect_decreasing(F&& e_of_c, double target) {
  double lo = 0.0, hi = 1.0;
  while (e_of_c(hi) > target) {
    hi *= 2.0;
    if (hi > 1e6) throw std::invalid_argument("restitution too small to calibrate");
  }
  for (int i = 0; i < 60 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (e_of_c(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double rebound_ratio(double c, double p) {
  // The elastic contact lasts ~3.2 dimensionless time units; 2e-4 steps resolve e to ~1e-7.
  const double h = 2e-4;
  State s{0.0, 1.0};
  for (int step = 0; step < 10'000'000; ++step) {
    const State k1 = derivative(s, c, p);
    const State k2 = derivative({s.x + 0.5 * h * k1.x, s.v + 0.5 * h * k1.v}, c, p);
    const State k3 = derivative({s.x + 0.5 * h * k2.x, s.v + 0.5 * h * k2.v}, c, p);
    const State k4 = derivative({s.x + h * k3.x, s.v + h * k3.v}, c, p);
    const State next{s.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x),
                     s.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v)};
    if (next.x <= 0.0 && step > 0) {
      const double f = s.x / (s.x - next.x);  // linear interpolation to x = 0
      return -(s.v + f * (next.v - s.v));
    }
    if (next.v >= 0.0 && next.x <= 0.0) return 0.0;
    s = next;
  }
  return 0.0;  // over-damped: never leaves contact within the horizon
}

double tsuji_alpha(double restitution) {
  if (!(restitution > 0 && restitution <= 1)) throw std::invalid_argument("restitution must be in (0, 1]");
  if (restitution == 1.0) return 0.0;
  return bisect_decreasing([](double c) { return rebound_ratio(c, 0.25); }, restitution);
}

double lammps_gamma_for_restitution(double restitution, double k_n, double m_eff, double r_eff, double speed) {
  if (restitution == 1.0) return 0.0;
  const double beta = bisect_decreasing([](double c) { return rebound_ratio(c, 0.5); }, restitution);
  // Scales of the dimensionless collision: delta0^{5/4} = v sqrt(m/(K sqrt R)), t0 = delta0 / v.
  const double delta0 = std::pow(speed * std::sqrt(m_eff / (k_n * std::sqrt(r_eff))), 0.8);
  const double t0 = delta0 / speed;
  return beta / (std::sqrt(r_eff * delta0) * t0);
}

double paper_formula_gamma(double restitution, double k_n, double m_eff) {
  const double log_e = std::log(restitution);
  const double alpha = std::pow(2.0 * log_e / 3.14159265358979323846, 2);
  return std::sqrt(2.0 * alpha * k_n / (m_eff * (1.0 + 0.25 * alpha)));
}

}  // namespace clogmap::engine
