#include "sweep/aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/recirculation.hpp"
#include "sweep/task_status.hpp"

namespace clogmap::sweep {
namespace {

std::optional<double> number_at(const json& object, const char* key) {
  if (!object.is_object()) return std::nullopt;
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

std::uint64_t count_of(const json& v) {
  return v.is_number_integer() && v.get<std::int64_t>() >= 0 ? v.get<std::uint64_t>() : 0;
}

std::uint64_t count_at(const json& object, const char* key) {
  if (!object.is_object()) return 0;
  const auto it = object.find(key);
  return it != object.end() ? count_of(*it) : 0;
}

// Adds one run's Bond-number distribution ({"samples", "histogram": {"counts": [...],
// "zero", "below", "above"}}).
void pool(PooledHistogram& into, const json& bond) {
  if (!bond.is_object() || !bond.contains("histogram") || !bond["histogram"].is_object()) return;
  const json& histogram = bond["histogram"];
  const auto counts = histogram.find("counts");
  if (counts != histogram.end() && counts->is_array())
    for (std::size_t b = 0; b < into.counts.size() && b < counts->size(); ++b) into.counts[b] += count_of((*counts)[b]);
  into.zero += count_at(histogram, "zero");
  into.below += count_at(histogram, "below");
  into.above += count_at(histogram, "above");
  into.samples += count_at(bond, "samples");
}

const json& bond_of(const json& result, const char* when) {
  static const json kNull;
  if (!result.contains("bond_number") || !result["bond_number"].contains(when)) return kNull;
  return result["bond_number"][when];
}

}  // namespace

RunAvalanches avalanches_of(const json& result) {
  RunAvalanches run;
  if (!result.is_object() || !result.contains("avalanches") || !result["avalanches"].is_object()) return run;
  const json& a = result["avalanches"];
  const json& size = a.value("size", json::array());
  const json& clogged = a.value("clogged", json::array());
  if (!size.is_array() || !clogged.is_array() || size.size() != clogged.size()) return run;
  for (std::size_t k = 0; k < size.size(); ++k) {
    if (!size[k].is_number_integer() || !clogged[k].is_boolean()) return {};
    run.size.push_back(size[k].get<std::int64_t>());
    run.clogged.push_back(clogged[k].get<bool>());
  }
  return run;
}

CostLedger ledger_of(const json& result) {
  CostLedger run;
  double* parts[3] = {&run.fill, &run.discharge, &run.tail};
  for (std::size_t k = 0; k < kLedgerKeys.size(); ++k) *parts[k] = number_at(result, kLedgerKeys[k]).value_or(0.0);
  return run;
}

bool throat_profile_is_flow(const json& result) {
  if (!result.is_object() || !result.contains("throat_profile") || !result.contains("exit_times_s")) return false;
  const json& times = result["exit_times_s"];
  const json& counts = result["throat_profile"].value("count", json::array());
  if (!times.is_array() || times.size() < 2 || !counts.is_array()) return false;
  const auto window = engine::ThroatProfile::window(times.front().get<double>(), times.back().get<double>());
  double exits = 0, crossings = 0;
  for (const json& t : times)
    if (t.get<double>() >= window.from_s && t.get<double>() <= window.to_s) ++exits;
  for (const json& c : counts) crossings += static_cast<double>(count_of(c));
  return exits > 0 && crossings >= kMinCrossingsPerExit * exits;
}

std::optional<double> wall_time_of(const json& record) {
  if (!record.is_object() || !record.contains("result")) return std::nullopt;
  return number_at(record["result"], "wall_time_s");
}

void CostLedger::add(const CostLedger& other) {
  fill += other.fill;
  discharge += other.discharge;
  tail += other.tail;
}

Interval wilson_interval(std::size_t k, std::size_t n, double z) {
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  // Clamp the rounding at the ends: k = 0 gives lo = 0 exactly, k = n gives hi = 1.
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

Stat summarize_weighted(const std::vector<double>& values, const std::vector<double>& weights) {
  Stat s;
  double v1 = 0.0, v2 = 0.0, weighted = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (weights[i] <= 0.0) continue;
    ++s.n;
    v1 += weights[i];
    v2 += weights[i] * weights[i];
    weighted += weights[i] * values[i];
  }
  if (s.n == 0) return s;
  const double mean = weighted / v1;
  s.mean = mean;
  if (s.n >= 2) {
    double squares = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (weights[i] > 0.0) squares += weights[i] * (values[i] - mean) * (values[i] - mean);
    s.std = std::sqrt(squares / (v1 - v2 / v1));
  }
  return s;
}

Stat summarize(const std::vector<double>& values) {
  return summarize_weighted(values, std::vector<double>(values.size(), 1.0));
}

BoundaryFit fit_boundary(const std::vector<double>& g_values, const std::vector<double>& phi_values,
                         const std::vector<std::vector<std::optional<double>>>& p) {
  BoundaryFit fit;
  for (std::size_t gi = 0; gi < g_values.size(); ++gi) {
    std::optional<std::size_t> previous;  // last phi > 0 with a defined probability
    for (std::size_t fi = 0; fi < phi_values.size(); ++fi) {
      if (!(phi_values[fi] > 0) || !p[gi][fi]) continue;
      if (previous && *p[gi][*previous] < 0.5 && *p[gi][fi] >= 0.5) {
        const double l1 = std::log10(phi_values[*previous]), l2 = std::log10(phi_values[fi]);
        const double p1 = *p[gi][*previous], p2 = *p[gi][fi];
        fit.g.push_back(g_values[gi]);
        fit.phi_c.push_back(std::pow(10.0, l1 + (0.5 - p1) * (l2 - l1) / (p2 - p1)));
        break;
      }
      previous = fi;
    }
  }
  const std::size_t n = fit.g.size();
  if (n < 2) return fit;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += std::log10(fit.g[i]);
    my += std::log10(fit.phi_c[i]);
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = std::log10(fit.g[i]) - mx;
    sxx += dx * dx;
    sxy += dx * (std::log10(fit.phi_c[i]) - my);
  }
  if (!(sxx > 0)) return fit;  // all crossings at one gravity: no slope
  const double slope = sxy / sxx;
  fit.slope = slope;
  fit.intercept = my - slope * mx;
  if (n >= 3) {
    double residuals = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = std::log10(fit.phi_c[i]) - (*fit.intercept + slope * std::log10(fit.g[i]));
      residuals += r * r;
    }
    fit.slope_stderr = std::sqrt(residuals / static_cast<double>(n - 2) / sxx);
  }
  return fit;
}

Aggregate aggregate(const SweepSpec& spec, const TaskSet& tasks, const std::vector<json>& records) {
  Aggregate out;
  out.points.resize(tasks.points.size());
  std::vector<std::array<std::vector<double>, kObservables.size()>> values(tasks.points.size());
  struct BinSamples {
    std::vector<double> v_m_per_s, crossings;
  };
  std::vector<std::array<BinSamples, engine::ThroatProfile::kBins>> profile(tasks.points.size());
  std::vector<std::vector<RunAvalanches>> avalanche_runs(tasks.points.size());
  bool have_x = false;

  for (const Task& task : tasks.tasks) {  // task order: the same sums whatever the history
    const json& record = records[task.index];
    if (record.is_null()) continue;
    PointSummary& point = out.points[task.point];
    ++point.recorded;
    const TaskStatus status = record_status(record);
    switch (status) {
      case TaskStatus::drained: ++point.drained; break;
      case TaskStatus::clogged: ++point.clogged; break;
      case TaskStatus::timeout: ++point.timeout; break;
      case TaskStatus::wall_stuck: ++point.wall_stuck; break;
      case TaskStatus::unstable: ++point.unstable; break;
      case TaskStatus::failed: ++point.failed; break;
    }
    static const json kNoResult;
    const json& result = record.contains("result") ? record["result"] : kNoResult;
    if (result.is_object()) {
      const CostLedger run = ledger_of(result);
      point.particle_steps.add(run);
      out.particle_steps.add(run);
      if (const auto v = number_at(result, "max_overlap_ratio_seen"))
        point.max_overlap_ratio_seen = std::max(point.max_overlap_ratio_seen.value_or(0.0), *v);
    }
    if (!counts_for_clogging(status)) continue;
    for (std::size_t o = 0; o < kObservables.size(); ++o)
      if (const auto v = number_at(result, kObservables[o].key)) values[task.point][o].push_back(*v);
    if (result.contains("throat_profile")) {
      const json& tp = result["throat_profile"];
      const bool flow = throat_profile_is_flow(result);
      bool crossed = false;
      for (std::size_t b = 0; b < engine::ThroatProfile::kBins; ++b) {
        if (tp.contains("v_m_per_s") && b < tp["v_m_per_s"].size() && tp["v_m_per_s"][b].is_number() &&
            tp.contains("count") && b < tp["count"].size()) {
          crossed = true;
          if (flow) {
            profile[task.point][b].v_m_per_s.push_back(tp["v_m_per_s"][b].get<double>());
            profile[task.point][b].crossings.push_back(tp["count"][b].get<double>());
          }
        }
        if (!have_x && tp.contains("x_m") && b < tp["x_m"].size() && tp["x_m"][b].is_number())
          out.throat_x_m[b] = tp["x_m"][b].get<double>();
      }
      have_x = have_x || tp.contains("x_m");
      if (crossed && !flow) ++point.throat_column_runs;
    }
    if (RunAvalanches run = avalanches_of(result); !run.size.empty())
      avalanche_runs[task.point].push_back(std::move(run));
    pool(point.bond_at_plug_removal, bond_of(result, "at_plug_removal"));
    pool(point.bond_during_flow, bond_of(result, "during_flow"));
  }

  for (std::size_t p = 0; p < out.points.size(); ++p) {
    PointSummary& point = out.points[p];
    const std::size_t n = point.counted();
    if (n > 0) {
      point.clog_probability = static_cast<double>(point.clogged) / static_cast<double>(n);
      const Interval ci = wilson_interval(point.clogged, n);
      point.clog_probability_lo = ci.lo;
      point.clog_probability_hi = ci.hi;
    }
    for (std::size_t o = 0; o < kObservables.size(); ++o) point.observables[o] = summarize(values[p][o]);
    for (std::size_t b = 0; b < engine::ThroatProfile::kBins; ++b)
      point.throat_v[b] = summarize_weighted(profile[p][b].v_m_per_s, profile[p][b].crossings);
    if (!avalanche_runs[p].empty()) point.clog_rate = clog_rate(avalanche_runs[p], engine::kArchAtOpeningGrains);
  }

  for (std::size_t a = 0; a < spec.grid.size(); ++a) {
    if (spec.grid[a].path == kGravityAxis) out.gravity_axis = a;
    if (spec.grid[a].path == kCohesionAxis) out.cohesion_axis = a;
  }
  if (!out.gravity_axis || !out.cohesion_axis) return out;
  const std::size_t ga = *out.gravity_axis, fa = *out.cohesion_axis;
  const Axis& g_axis = spec.grid[ga];
  const Axis& phi_axis = spec.grid[fa];
  // Cohesion in ascending order for the crossing search (the spec may list it any way).
  std::vector<std::size_t> phi_order(phi_axis.values.size());
  for (std::size_t i = 0; i < phi_order.size(); ++i) phi_order[i] = i;
  std::stable_sort(phi_order.begin(), phi_order.end(), [&](std::size_t x, std::size_t y) {
    return phi_axis.values[x].get<double>() < phi_axis.values[y].get<double>();
  });
  std::vector<double> g_values, phi_values;
  for (const json& v : g_axis.values) g_values.push_back(v.get<double>());
  for (std::size_t i : phi_order) phi_values.push_back(phi_axis.values[i].get<double>());

  std::map<std::vector<std::size_t>, std::size_t> slice_of;  // other-axis indices -> slice
  for (std::size_t p = 0; p < tasks.points.size(); ++p) {
    std::vector<std::size_t> key;
    std::string label;
    for (std::size_t a = 0; a < spec.grid.size(); ++a) {
      if (a == ga || a == fa) continue;
      key.push_back(tasks.points[p].axis_index[a]);
      label += (label.empty() ? "" : ", ") + spec.grid[a].path + "=" +
               value_text(spec.grid[a].values[tasks.points[p].axis_index[a]]);
    }
    const auto [it, fresh] = slice_of.emplace(key, out.slices.size());
    if (fresh) out.slices.push_back({{}, label, {}});
    out.slices[it->second].points.push_back(p);
  }
  for (Slice& slice : out.slices) {
    std::vector<std::vector<std::optional<double>>> p(g_values.size(),
                                                      std::vector<std::optional<double>>(phi_values.size()));
    for (std::size_t point : slice.points) {
      const auto& idx = tasks.points[point].axis_index;
      const std::size_t rank =
          static_cast<std::size_t>(std::find(phi_order.begin(), phi_order.end(), idx[fa]) - phi_order.begin());
      p[idx[ga]][rank] = out.points[point].clog_probability;
    }
    slice.fit = fit_boundary(g_values, phi_values, p);
  }
  return out;
}

}  // namespace clogmap::sweep
