#include "config/inert_keys.hpp"

#include <algorithm>

#include "config/json_path.hpp"
#include "config/run_config_json.hpp"

namespace clogmap::config {

bool is_mode_key(const std::string& dotted) {
  for (const char* key : {"preset", "particles.diameter.distribution", "damping.mode", "damping.gamma_n_from",
                          "damping.gamma_n_per_m_s", "dt_s", "material.rolling_resistance", "recirculate"})
    if (dotted == key) return true;
  return false;
}

std::vector<InertKey> inert_keys(const engine::RunConfig& c, const json& resolved) {
  using engine::SizeDistribution;
  std::vector<InertKey> out;
  auto add = [&out](const char* key, const std::string& mode) { out.push_back({key, mode}); };
  auto mode_of = [&resolved](const char* key) {
    const json& value = *find_path(resolved, key);
    return std::string(key) + "=" + (value.is_string() ? value.get<std::string>() : value.dump());
  };

  // Which size parameters each distribution reads (engine/sizes.cpp, material.cpp).
  const SizeDistribution dist = c.particles.diameter.distribution;
  const std::string distribution = mode_of("particles.diameter.distribution");
  const bool uniform = dist == SizeDistribution::uniform_diameter || dist == SizeDistribution::uniform_radius;
  if (dist != SizeDistribution::lognormal) add("particles.diameter.sigma", distribution);
  if (uniform || dist == SizeDistribution::table) add("particles.diameter.median_m", distribution);
  if (dist == SizeDistribution::monodisperse || dist == SizeDistribution::table) {
    add("particles.diameter.min_m", distribution);
    add("particles.diameter.max_m", distribution);
  }
  if (dist != SizeDistribution::table)
    for (const char* key : {"particles.diameter.table", "particles.diameter.table_basis", "particles.diameter.table_cumulative"})
      add(key, distribution);

  // Restitution damping has no gamma_n; gran/hertz/history derives it from e at a reference
  // pair and speed, from the paper's formula (no speed), or takes it as given (no e at all).
  if (c.damping.mode == engine::DampingMode::restitution) {
    const std::string mode = mode_of("damping.mode");
    for (const char* key : {"damping.gamma_n_from", "damping.gamma_n_per_m_s", "damping.reference_radius_m",
                            "damping.reference_speed_m_per_s"})
      add(key, mode);
  } else if (c.damping.gamma_n_from == engine::GammaSource::value) {
    const std::string mode = "damping.gamma_n_per_m_s given";
    for (const char* key : {"damping.reference_radius_m", "damping.reference_speed_m_per_s", "material.restitution"})
      add(key, mode);
  } else if (c.damping.gamma_n_from == engine::GammaSource::paper_formula) {
    add("damping.reference_speed_m_per_s", mode_of("damping.gamma_n_from"));
  }

  // Without rolling resistance its constants have nothing to act on.
  if (c.material.rolling_resistance == engine::RollingModel::none)
    for (const char* key : {"material.rolling_stiffness_N_per_m", "material.rolling_damping_N_s_per_m",
                            "material.rolling_friction"})
      add(key, "material.rolling_resistance=\"none\"");

  // A grain count ends only a recirculating run (without it the run ends drained at 95 % of N).
  if (!c.recirculate) add("recirculate_grains", "recirculate=false");

  // The cohesion model chooses how a work of adhesion acts; with none, between disks or at the
  // walls, both models are the same Hertz contact.
  const double wall_phi = c.material.wall_cohesion_N_per_m < 0 ? c.material.cohesion_N_per_m
                                                               : c.material.wall_cohesion_N_per_m;
  if (c.material.cohesion_N_per_m == 0 && wall_phi == 0)
    out.push_back({"material.cohesion_model", "material.cohesion_N_per_m=0 (no cohesion, at the walls either)",
                   {"material.cohesion_N_per_m", "material.wall_cohesion_N_per_m"}});

  // force_dt only lets a given dt_s exceed the stable bound.
  if (!(c.dt_s > 0)) add("force_dt", mode_of("dt_s"));
  return out;
}

void refuse_inert_keys(const engine::RunConfig& typed, const json& resolved, const json& defaults,
                       const std::vector<std::string>& set_per_task) {
  for (const InertKey& inert : inert_keys(typed, resolved)) {
    const bool decided_per_task = std::any_of(inert.causes.begin(), inert.causes.end(), [&](const std::string& c) {
      return std::find(set_per_task.begin(), set_per_task.end(), c) != set_per_task.end();
    });
    if (decided_per_task) continue;
    const json* value = find_path(resolved, inert.key);
    const json* fallback = find_path(defaults, inert.key);
    if (value != nullptr && fallback != nullptr && *value != *fallback)
      throw InputError(inert.key, "has no effect under " + inert.mode + "; remove it (its default is " +
                                      fallback->dump() + ")");
  }
}

}  // namespace clogmap::config
