#include <optional>

#include "config/run_config_json.hpp"

namespace clogmap::config {
namespace {

template <typename T>
json optional_json(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json bond_json(const engine::BondHistogram& h) {
  json edges = json::array();
  for (int b = 0; b <= engine::BondHistogram::kBins; ++b) edges.push_back(engine::BondHistogram::bin_lower_edge(b));
  return {{"mean", optional_json(h.mean())},
          {"geometric_mean", optional_json(h.geometric_mean())},
          {"samples", h.samples},
          {"histogram",
           {{"log10_min", engine::BondHistogram::kLog10Min},
            {"bins_per_decade", engine::BondHistogram::kBinsPerDecade},
            {"edges", edges},
            {"counts", h.counts},
            {"zero", h.zero},
            {"below", h.below},
            {"above", h.above}}}};
}

}  // namespace

json result_to_json(const engine::RunResult& r, const json& resolved_config) {
  json exit_times = json::array(), exit_x = json::array(), exit_vx = json::array(), exit_vy = json::array(),
       exit_r = json::array();
  for (const auto& e : r.exits) {
    exit_times.push_back(e.time_s);
    exit_x.push_back(e.x_m);
    exit_vx.push_back(e.vx_m_per_s);
    exit_vy.push_back(e.vy_m_per_s);
    exit_r.push_back(e.radius_m);
  }
  json profile_v = json::array();
  for (const auto& v : r.throat_profile.v_m_per_s) profile_v.push_back(optional_json(v));
  json out = {
      {"status", engine::to_string(r.status)},
      {"n_particles", r.n_particles},
      {"discharged", r.discharged},
      {"discharged_fraction", r.discharged_fraction},
      {"flow_rate_per_s", optional_json(r.flow_rate_per_s)},
      {"flow_rate_kg_per_s", optional_json(r.flow_rate_kg_per_s)},
      {"clog_time_s", optional_json(r.clog_time_s)},
      {"avalanche_size", optional_json(r.avalanche_size)},
      {"restarts", r.restarts},
      {"mean_speed_m_per_s", r.speed.mean_m_per_s},
      {"speed_std_m_per_s", r.speed.std_m_per_s},
      {"speed_percentiles", {{"vy_p5_m_per_s", r.speed.vy_p5_m_per_s}, {"vy_p95_m_per_s", r.speed.vy_p95_m_per_s}}},
      {"speed_histogram",
       {{"max_m_per_s", r.speed.histogram_max_m_per_s}, {"counts", r.speed.histogram}, {"samples", r.speed.samples}}},
      {"throat_profile",
       {{"x_m", r.throat_profile.x_m},
        {"v_m_per_s", profile_v},
        {"count", r.throat_profile.count},
        {"peak_m_per_s", optional_json(r.throat_profile.peak_m_per_s)},
        {"flatness", optional_json(r.throat_profile.flatness)}}},
      {"bond_number", {{"at_plug_removal", bond_json(r.bond_at_plug_removal)}, {"during_flow", bond_json(r.bond_during_flow)}}},
      {"exit_times_s", exit_times},
      {"exits", {{"x_m", exit_x}, {"vx_m_per_s", exit_vx}, {"vy_m_per_s", exit_vy}, {"radius_m", exit_r}}},
      {"dt_s", r.dt_s},
      {"steps", r.steps},
      {"fill_steps", r.fill_steps},
      {"sim_time_s", r.sim_time_s},
      {"fill_time_s", r.fill_time_s},
      {"fill_settled", r.fill_settled},
      {"packing_fraction", r.packing_fraction},
      {"t_drain_estimate_s", r.t_drain_estimate_s},
      {"max_time_s", r.max_time_s},
      {"wall_time_s", r.wall_time_s},
      {"particle_steps", r.particle_steps},
      {"fill_particle_steps", r.fill_particle_steps},
      {"discharge_particle_steps", r.discharge_particle_steps},
      {"tail_particle_steps", r.tail_particle_steps},
      {"tail_time_s", r.tail_time_s},
      {"max_overlap_ratio_seen", r.max_overlap_ratio_seen},
      {"particle_steps_per_s", r.particle_steps_per_s},
      {"seed", r.seed},
      {"model_version", engine::kModelVersion},
      {"config", resolved_config},
  };
  if (r.status == engine::RunStatus::unstable) out["unstable_reason"] = r.unstable_reason;
  return out;
}

}  // namespace clogmap::config
