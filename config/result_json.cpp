// The result JSON of one run: the registry's scalars (config/result_keys.hpp), then the
// structured parts (distributions, profiles, exits) and the resolved config.
#include <optional>

#include "config/result_keys.hpp"
#include "config/run_config_json.hpp"
#include "engine/recirculation.hpp"

namespace clogmap::config {
namespace {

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
      {"model_version", engine::kModelVersion},
      {"config", resolved_config},
  };
  for (const ResultScalar& scalar : kResultScalars) out[scalar.key] = scalar.value(r);
  if (r.status == engine::RunStatus::unstable) out["unstable_reason"] = r.unstable_reason;
  if (resolved_config.is_object() && resolved_config.value("unclog_taps", 0) > 0) {
    out["avalanche_sizes"] = r.avalanche_sizes;
    out["failed_taps"] = r.failed_taps;
  }
  if (resolved_config.is_object() && resolved_config.value("recirculate", false)) {
    json start = json::array(), last_exit = json::array(), end = json::array(), size = json::array(),
         clogged = json::array();
    for (const engine::Avalanche& a : r.avalanches) {
      start.push_back(a.start_s);
      last_exit.push_back(a.size > 0 ? json(a.last_exit_s) : json(nullptr));
      end.push_back(a.end_s);
      size.push_back(a.size);
      clogged.push_back(a.clogged);
    }
    out["avalanches"] = {
        {"start_s", start}, {"last_exit_s", last_exit}, {"end_s", end}, {"size", size}, {"clogged", clogged}};
    out["arch_at_opening"] = optional_json(engine::arch_at_opening(r.avalanches));
  }
  return out;
}

}  // namespace clogmap::config
