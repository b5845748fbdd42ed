#include "sweep/law.hpp"

#include <cmath>
#include <cstdio>

#include "config/number_text.hpp"
#include "config/run_config_json.hpp"
#include "engine/material.hpp"

namespace clogmap::sweep {

using nlohmann::json;

namespace {

constexpr double kZ95 = 1.959963984540054;

double number(const json& node, const char* key, const std::string& where) {
  if (!node.is_object() || !node.contains(key) || !node[key].is_number())
    throw config::InputError(where + "." + key, "expected a number");
  return node[key].get<double>();
}

double mean_radius(const engine::RunConfig& c) { return 0.5 * engine::mean_diameter_m(c.particles.diameter); }

// The shape of a size distribution, scale removed: its kind and its extremes over the mean.
std::string size_shape(const engine::SizeParams& s) {
  const double mean = engine::mean_diameter_m(s);
  return std::string(s.distribution == engine::SizeDistribution::uniform_diameter ? "uniform_diameter"
                     : s.distribution == engine::SizeDistribution::uniform_radius ? "uniform_radius"
                     : s.distribution == engine::SizeDistribution::lognormal      ? "lognormal"
                     : s.distribution == engine::SizeDistribution::monodisperse   ? "monodisperse"
                                                                                  : "table") +
         " from " + config::significant_text(engine::smallest_diameter_m(s) / mean, 4) + " to " +
         config::significant_text(engine::largest_diameter_m(s) / mean, 4) + " <d>" +
         (s.distribution == engine::SizeDistribution::lognormal ? ", sigma " + config::significant_text(s.sigma, 4) : "");
}

// The numbers besides kappa that the law depends on (docs/model.md §8), each with its key.
struct Number {
  const char* key;
  const char* name;
  double value;
};

std::vector<Number> dimensionless_numbers(const engine::RunConfig& c) {
  const double d = engine::mean_diameter_m(c.particles.diameter);
  return {{"hopper.orifice_m", "D/<d>", c.hopper.orifice_m / d},
          {"material.restitution", "e", c.material.restitution},
          {"material.friction", "mu", c.material.friction},
          {"material.poisson_ratio", "nu", c.material.poisson_ratio},
          {"particles.count", "N", static_cast<double>(c.particles.count)},
          {"hopper.included_angle_deg", "the hopper's angle [deg]", c.hopper.included_angle_deg},
          {"hopper.top_width_m", "top width/<d>", c.hopper.top_width_m / d},
          {"hopper.height_m", "height/<d>", c.hopper.height_m / d},
          {"hopper.throat_length_m", "throat/<d>", c.hopper.throat_length_m / d},
          {"material.wall_cohesion_N_per_m", "wall phi / phi",
           c.material.cohesion_N_per_m > 0 ? c.material.wall_cohesion_N_per_m / c.material.cohesion_N_per_m : 1.0},
          {"unclog_taps", "taps", static_cast<double>(c.unclog_taps)},
          {"fill.batch_fraction", "fill batch fraction", c.fill.batch_fraction},
          {"fill.settle_speed_factor", "settle speed factor", c.fill.settle_speed_factor}};
}

// The modes: a law measured under one says nothing of another.
std::vector<std::pair<const char*, int>> modes(const engine::RunConfig& c) {
  return {{"damping.mode", static_cast<int>(c.damping.mode)},
          {"material.friction_cap", static_cast<int>(c.material.friction_cap)},
          {"material.tangential_stiffness", static_cast<int>(c.material.tangential_stiffness)}};
}

}  // namespace

Law::Value Law::bond_at(double kappa) const {
  const double x = std::log(kappa / kappa0);
  const double ln_bond = a + b * x;
  const double sd = std::sqrt(covariance[0] + 2.0 * x * covariance[1] + x * x * covariance[2]);
  return {std::exp(ln_bond), std::exp(ln_bond - kZ95 * sd), std::exp(ln_bond + kZ95 * sd)};
}

Law parse_law(const json& file, const std::string& name) {
  if (!file.is_object() || file.value("format", std::string()) != "clogmap-law 1")
    throw config::InputError(name, "not a law file (format \"clogmap-law 1\"; science/law.py writes one)");
  Law law;
  law.source = file.value("source", json::object());
  if (!file.contains("domain_config")) throw config::InputError(name + ".domain_config", "missing");
  law.domain = config::to_run_config(config::resolve_run_json(file["domain_config"]));
  const json& range = file.value("kappa_range", json());
  if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number())
    throw config::InputError(name + ".kappa_range", "expected [lo, hi]");
  law.kappa_lo = range[0].get<double>();
  law.kappa_hi = range[1].get<double>();
  const json& fit = file.value("fit", json());
  const std::string at = name + ".fit";
  law.kappa0 = number(fit, "kappa0", at);
  law.a = number(fit, "a", at);
  law.b = number(fit, "b", at);
  law.chi2 = number(fit, "chi2", at);
  law.dof = static_cast<int>(number(fit, "dof", at));
  law.p_lack_of_fit = number(fit, "p_lack_of_fit", at);
  const json& cov = fit.value("covariance", json());
  if (!cov.is_array() || cov.size() != 2 || !cov[0].is_array() || cov[0].size() != 2 || !cov[1].is_array() ||
      cov[1].size() != 2)
    throw config::InputError(at + ".covariance", "expected a 2 x 2 matrix");
  law.covariance = {cov[0][0].get<double>(), cov[0][1].get<double>(), cov[1][1].get<double>()};
  const json& points = file.value("points", json());
  if (!points.is_array()) throw config::InputError(name + ".points", "expected an array");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::string where = name + ".points[" + std::to_string(i) + "]";
    law.points.push_back({number(points[i], "kappa", where), number(points[i], "bond", where),
                          number(points[i], "bond_lo", where), number(points[i], "bond_hi", where)});
  }
  return law;
}

double stiffness_number(const engine::RunConfig& c) {
  return c.material.youngs_modulus_Pa /
         (c.particles.density_kg_m3 * engine::gravity_m_per_s2(c) * mean_radius(c));
}

Prediction predict(const Law& law, const engine::RunConfig& c) {
  Prediction p{};
  p.kappa = stiffness_number(c);
  p.mean_radius_m = mean_radius(c);
  p.orifice_over_mean_diameter = c.hopper.orifice_m / (2.0 * p.mean_radius_m);
  p.weight_N_per_m = c.particles.density_kg_m3 * engine::gravity_m_per_s2(c) * p.mean_radius_m * p.mean_radius_m;
  p.bond_c = law.bond_at(p.kappa);
  p.phi_c = p.bond_c.bond * p.weight_N_per_m;
  p.phi_c_lo = p.bond_c.bond_lo * p.weight_N_per_m;
  p.phi_c_hi = p.bond_c.bond_hi * p.weight_N_per_m;
  p.bond = c.material.cohesion_N_per_m / p.weight_N_per_m;
  p.side = c.material.cohesion_N_per_m > p.phi_c_hi   ? "clog side"
           : c.material.cohesion_N_per_m < p.phi_c_lo ? "flow side"
                                                       : "within the interval of phi_c";

  if (p.kappa < law.kappa_lo || p.kappa > law.kappa_hi) {
    const double decades = std::log10(p.kappa < law.kappa_lo ? law.kappa_lo / p.kappa : p.kappa / law.kappa_hi);
    p.outside.push_back({"material.youngs_modulus_Pa, particles.density_kg_m3, gravity_G",
                         "kappa = E/(rho g <R>) = " + config::significant_text(p.kappa, 4) + " lies " + config::significant_text(decades, 4) +
                             " decade(s) " + (p.kappa < law.kappa_lo ? "below" : "above") + " the measured " +
                             config::significant_text(law.kappa_lo, 4) + " to " + config::significant_text(law.kappa_hi, 4)});
  }
  const std::vector<Number> mine = dimensionless_numbers(c), measured = dimensionless_numbers(law.domain);
  for (std::size_t i = 0; i < mine.size(); ++i)
    if (std::fabs(mine[i].value - measured[i].value) > 1e-6 * std::fabs(measured[i].value))
      p.outside.push_back({mine[i].key, std::string(mine[i].name) + " = " + config::significant_text(mine[i].value, 4) +
                                            " where the law has " + config::significant_text(measured[i].value, 4)});
  if (size_shape(c.particles.diameter) != size_shape(law.domain.particles.diameter))
    p.outside.push_back({"particles.diameter", "sizes " + size_shape(c.particles.diameter) + " where the law has " +
                                                   size_shape(law.domain.particles.diameter)});
  const auto my_modes = modes(c), measured_modes = modes(law.domain);
  for (std::size_t i = 0; i < my_modes.size(); ++i)
    if (my_modes[i].second != measured_modes[i].second)
      p.outside.push_back({my_modes[i].first, std::string(my_modes[i].first) + " differs from the law's"});
  return p;
}

}  // namespace clogmap::sweep
