#include "config/plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "config/number_text.hpp"
#include "engine/material.hpp"

namespace clogmap::config {
namespace {

// Surface gravities in m/s^2 that people type for the body they mean, and that body in G.
struct Body {
  const char* name;
  double m_per_s2;
  const char* in_G;
};
constexpr Body kBodies[] = {{"the Moon", 1.62, "0.165 G"}, {"Mars", 3.71, "0.379 G"}, {"Earth", 9.81, "1 G"}};

std::string gravity_message(double g) {
  std::string text = "gravity_G " + significant_text(g, 3) + ": gravity is in G = 9.8 m/s^2";
  for (const Body& body : kBodies)
    if (std::abs(g - body.m_per_s2) <= 0.03 * body.m_per_s2)
      return text + "; " + body.name + " is " + body.in_G;
  return text + ", so this is " + significant_text(g * engine::kStandardGravity, 3) +
         " m/s^2 (Earth is 1 G, Mars 0.379 G, the Moon 0.165 G); m/s^2 typed?";
}

std::string cohesion_message(const char* key, const char* symbol, double phi) {
  return std::string(key) + ": " + symbol + " = " + significant_text(phi, 3) +
         " N/m: is it a stress in Pa? phi is a work of adhesion in N/m = J/m^2; see docs/cohesion.md";
}

void add_contact_law(const engine::RunConfig& c, std::vector<PlausibilityWarning>& out) {
  const double rho = c.particles.density_kg_m3;
  if (rho < kImplausibleDensity_kg_m3)
    out.push_back({"particles.density_kg_m3", "particles.density_kg_m3 " + significant_text(rho, 3) +
                                                  " kg/m^3: g/cm^3 typed? basalt is ~3000 kg/m^3"});
  const double phi = c.material.cohesion_N_per_m;
  if (phi > kImplausibleCohesion_N_per_m)
    out.push_back({"material.cohesion_N_per_m", cohesion_message("material.cohesion_N_per_m", "phi", phi)});
  const double phi_wall = c.material.wall_cohesion_N_per_m;
  if (phi_wall > kImplausibleCohesion_N_per_m && phi_wall != phi)
    out.push_back({"material.wall_cohesion_N_per_m",
                   cohesion_message("material.wall_cohesion_N_per_m", "phi_wall", phi_wall)});
  const double e = c.material.youngs_modulus_Pa;
  if (e < kImplausibleYoungsModulus_Pa)
    out.push_back({"material.youngs_modulus_Pa", "material.youngs_modulus_Pa " + significant_text(e, 3) +
                                                     " Pa: GPa typed? E is in Pa (" + significant_text(e, 3) + " GPa is " +
                                                     significant_text(e * 1e9, 3) + " Pa)"});
}

}  // namespace

std::vector<PlausibilityWarning> plausibility_warnings(const engine::RunConfig& c) {
  std::vector<PlausibilityWarning> out;
  if (c.gravity_G >= kImplausibleGravityLo_G && c.gravity_G <= kImplausibleGravityHi_G)
    out.push_back({"gravity_G", gravity_message(c.gravity_G)});
  add_contact_law(c, out);
  const double d = engine::mean_diameter_m(c.particles.diameter);
  if (c.hopper.orifice_m < kImplausibleOrificeDiameters * d)
    out.push_back({"hopper.orifice_m", "hopper.orifice_m " + significant_text(c.hopper.orifice_m * 1e3, 3) + " mm is under 2 <d> = " +
                                           significant_text(2 * d * 1e3, 3) + " mm: it clogs at once"});
  // A fill cap shorter than the pour can take: every batch waits at least until its largest disk
  // has fallen one diameter, sqrt(2 d_max / g) (engine/fill.cpp), so the pile cannot settle.
  // A cap may cut a fill short on purpose (quick tests), hence a warning, not a refusal.
  if (c.fill.max_time_s > 0) {
    const int n = c.particles.count;
    const int batch = std::max(1, static_cast<int>(std::lround(c.fill.batch_fraction * n)));
    const int batches = (n + batch - 1) / batch;
    const double pour = batches * std::sqrt(2.0 * engine::largest_diameter_m(c.particles.diameter) /
                                            engine::gravity_m_per_s2(c));
    if (c.fill.max_time_s < pour)
      out.push_back({"fill.max_time_s", "fill.max_time_s " + significant_text(c.fill.max_time_s, 3) + " s is shorter than the pour of " +
                                            std::to_string(batches) + " batches can take (at least " + significant_text(pour, 3) +
                                            " s): the fill will stop at its cap unsettled (fill_settled false)"});
  }
  return out;
}

std::vector<PlausibilityWarning> contact_plausibility_warnings(const engine::RunConfig& c) {
  std::vector<PlausibilityWarning> out;
  add_contact_law(c, out);
  return out;
}

}  // namespace clogmap::config
