// The top-level scalar keys of a run's result JSON, each defined once with its unit, its value and how
// far the sweep carries it. config/result_json.cpp writes every entry; sweep/aggregate
// averages the per_point ones; sweep/output_hdf5.cpp makes /tasks columns of per_task and
// per_point ones. A new scalar is one line here (plus its RunResult field).
#pragma once

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>

#include "engine/result.hpp"

namespace clogmap::config {

using nlohmann::json;

enum class SweepUse : unsigned char {
  result_only,  // the result JSON and the journal only (wall-clock figures must stay here:
                // the sweep's outputs are bit-identical whatever the machine)
  per_task,     // also a column of results.h5 /tasks
  per_point,    // also a /tasks column and mean / std per grid point (CSV, results.h5 /points)
};

struct ResultScalar {
  const char* key;    // the result JSON key (public interface)
  const char* units;  // "1" for counts and ratios
  json (*value)(const engine::RunResult&);
  SweepUse use;
};

template <typename T>
json optional_json(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

using R = engine::RunResult;
// The per_point entries come first, in the order of the CSV's columns.
inline constexpr std::array<ResultScalar, 23> kResultScalars{{
    {"discharged_fraction", "1", [](const R& r) { return json(r.discharged_fraction); }, SweepUse::per_point},
    {"flow_rate_per_s", "1/s", [](const R& r) { return optional_json(r.flow_rate_per_s); }, SweepUse::per_point},
    {"flow_rate_kg_per_s", "kg/s", [](const R& r) { return optional_json(r.flow_rate_kg_per_s); }, SweepUse::per_point},
    {"clog_time_s", "s", [](const R& r) { return optional_json(r.clog_time_s); }, SweepUse::per_point},
    {"avalanche_size", "1", [](const R& r) { return optional_json(r.avalanche_size); }, SweepUse::per_point},
    {"restarts", "1", [](const R& r) { return json(r.restarts); }, SweepUse::per_point},
    {"mean_speed_m_per_s", "m/s", [](const R& r) { return json(r.speed.mean_m_per_s); }, SweepUse::per_point},
    {"packing_fraction", "1", [](const R& r) { return json(r.packing_fraction); }, SweepUse::per_point},
    {"n_particles", "1", [](const R& r) { return json(r.n_particles); }, SweepUse::per_task},
    {"discharged", "1", [](const R& r) { return json(r.discharged); }, SweepUse::per_task},
    {"speed_std_m_per_s", "m/s", [](const R& r) { return json(r.speed.std_m_per_s); }, SweepUse::per_task},
    {"dt_s", "s", [](const R& r) { return json(r.dt_s); }, SweepUse::per_task},
    {"steps", "1", [](const R& r) { return json(r.steps); }, SweepUse::per_task},
    {"fill_steps", "1", [](const R& r) { return json(r.fill_steps); }, SweepUse::per_task},
    {"sim_time_s", "s", [](const R& r) { return json(r.sim_time_s); }, SweepUse::per_task},
    {"fill_time_s", "s", [](const R& r) { return json(r.fill_time_s); }, SweepUse::per_task},
    {"fill_settled", "1", [](const R& r) { return json(r.fill_settled); }, SweepUse::result_only},
    {"t_drain_estimate_s", "s", [](const R& r) { return json(r.t_drain_estimate_s); }, SweepUse::per_task},
    {"max_time_s", "s", [](const R& r) { return json(r.max_time_s); }, SweepUse::per_task},
    {"particle_steps", "1", [](const R& r) { return json(r.particle_steps); }, SweepUse::per_task},
    {"wall_time_s", "s", [](const R& r) { return json(r.wall_time_s); }, SweepUse::result_only},
    {"particle_steps_per_s", "1/s", [](const R& r) { return json(r.particle_steps_per_s); }, SweepUse::result_only},
    {"seed", "1", [](const R& r) { return json(r.seed); }, SweepUse::result_only},
}};

constexpr std::size_t count_of_use(SweepUse use) {
  std::size_t n = 0;
  for (const ResultScalar& s : kResultScalars) n += s.use == use ? 1 : 0;
  return n;
}

// The entries of one use, in registry order.
template <SweepUse Use>
constexpr std::array<ResultScalar, count_of_use(Use)> scalars_of_use() {
  std::array<ResultScalar, count_of_use(Use)> out{};
  std::size_t i = 0;
  for (const ResultScalar& s : kResultScalars)
    if (s.use == Use) out[i++] = s;
  return out;
}

}  // namespace clogmap::config
