// phase_diagram.csv: one row per grid point, axis columns named by dotted path, then counts,
// the clog probability with its Wilson interval and mean/std of each observable. boundary.csv:
// one row per outer point of a boundary search, its critical value, interval and counts.
#include <charconv>
#include <cmath>

#include "sweep/boundary.hpp"
#include "sweep/journal.hpp"
#include "sweep/output.hpp"

namespace clogmap::sweep {
namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char ch : text) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return quoted + "\"";
}

std::string optional_text(const std::optional<double>& v) { return v ? number_text(*v) : std::string(); }

// The axis columns that open a per-point CSV: the header's names and one point's values.
std::string axis_header(const SweepSpec& spec) {
  std::string out;
  for (const Axis& axis : spec.grid) out += csv_field(axis.path) + ",";
  return out;
}

std::string axis_fields(const SweepData& data, std::size_t point) {
  std::string out;
  for (std::size_t a = 0; a < data.spec.grid.size(); ++a)
    out += csv_field(value_text(data.spec.grid[a].values[data.tasks.points[point].axis_index[a]])) + ",";
  return out;
}

}  // namespace

std::string number_text(double value) {
  if (!std::isfinite(value)) return {};
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, r.ptr);
}

std::string units_of_key(const std::string& path) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_N_per_m", "N/m"},     {"_m_per_s", "m/s"}, {"_per_m_s", "1/(m s)"},
      {"_kg_m3", "kg/m^3"},    {"_Pa", "Pa"},       {"_deg", "deg"},
      {"_G", "G (9.8 m/s^2)"}, {"_s", "s"},         {"_m", "m"}};
  for (const auto& [suffix, units] : kSuffixes) {
    const std::string s = suffix;
    if (path.size() > s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0) return units;
  }
  return "1";
}

std::string phase_diagram_csv(const SweepData& data) {
  std::string out;
  out += axis_header(data.spec);
  out += "repetitions,clogged,drained,timeout,unstable,failed,wall_stuck,clog_probability,clog_probability_lo,"
         "clog_probability_hi";
  for (const config::ResultScalar& o : kObservables) out += std::string(",") + o.key + "_mean," + o.key + "_std";
  for (const char* key : kLedgerKeys) out += std::string(",") + key;
  out += ",max_overlap_ratio_seen\n";
  for (std::size_t p = 0; p < data.tasks.points.size(); ++p) {
    const PointSummary& s = data.aggregate.points[p];
    out += axis_fields(data, p);
    // Appended field by field: one long operator+ chain trips a GCC 12 -Wrestrict false positive.
    for (const std::size_t count : {s.recorded, s.clogged, s.drained, s.timeout, s.unstable, s.failed, s.wall_stuck})
      out += std::to_string(count) + ",";
    out += optional_text(s.clog_probability);
    for (const auto* v : {&s.clog_probability_lo, &s.clog_probability_hi}) {
      out += ',';
      out += optional_text(*v);
    }
    for (const Stat& stat : s.observables)
      for (const auto* v : {&stat.mean, &stat.std}) {
        out += ',';
        out += optional_text(*v);
      }
    for (const double steps : {s.particle_steps.fill, s.particle_steps.discharge, s.particle_steps.tail}) {
      out += ',';
      out += optional_text(std::optional<double>(steps));
    }
    out += ',';
    out += optional_text(s.max_overlap_ratio_seen);
    out += "\n";
  }
  return out;
}

bool has_clog_rate(const SweepData& data) {
  for (const PointSummary& s : data.aggregate.points)
    if (s.clog_rate) return true;
  return false;
}

std::string clog_rate_csv(const SweepData& data) {
  std::string out;
  out += axis_header(data.spec);
  out += "runs,avalanches,clogs,censored,exposure_grains,mean_size,mean_size_lo,mean_size_hi,arches,decided,p0,p0_lo,"
         "p0_hi,p0_excess,ks_n,ks_d,ks_d_star,ks_passes,size_cv\n";
  for (std::size_t p = 0; p < data.tasks.points.size(); ++p) {
    out += axis_fields(data, p);
    const PointClogRate c = data.aggregate.points[p].clog_rate.value_or(PointClogRate{});
    const MeanSizeEstimate& m = c.mean_size;
    for (const std::size_t count : {c.runs, c.avalanches, m.clogs, m.censored}) out += std::to_string(count) + ",";
    out += number_text(m.exposure);
    for (const auto* v : {&m.mean, &m.lo, &m.hi}) {
      out += ',';
      out += optional_text(*v);
    }
    for (const std::size_t count : {c.arches, c.decided}) {
      out += ',';
      out += std::to_string(count);
    }
    for (const auto* v : {&c.p0, &c.p0_lo, &c.p0_hi, &c.p0_excess}) {
      out += ',';
      out += optional_text(*v);
    }
    out += ',';
    out += std::to_string(c.check.n);
    for (const auto* v : {&c.check.d, &c.check.d_star}) {
      out += ',';
      out += optional_text(*v);
    }
    out += ',';
    if (c.check.passes) out += *c.check.passes ? "1" : "0";
    out += ',';
    out += optional_text(c.check.cv);
    out += "\n";
  }
  return out;
}

std::string boundary_csv(const BoundaryData& data) {
  std::string out;
  for (const Axis& axis : data.spec.grid) out += csv_field(axis.path) + ",";
  out += "critical,critical_lo,critical_hi,width,runs,rounds,clogged,drained,other,stop_reason,p_below_range,"
         "p_above_range,wall_stuck\n";
  for (std::size_t p = 0; p < data.outer.points.size(); ++p) {
    const PointSearch& s = data.plan.points[p];
    const Assessment& a = s.assessment;
    for (std::size_t g = 0; g < data.spec.grid.size(); ++g)
      out += csv_field(value_text(data.spec.grid[g].values[data.outer.points[p].axis_index[g]])) + ",";
    for (const auto* v : {&a.critical, &a.critical_lo, &a.critical_hi}) {
      out += optional_text(*v);
      out += ',';
    }
    out += number_text(a.width) + ",";
    for (const std::size_t count : {s.recorded(), s.rounds, s.clogged, s.drained, s.other})
      out += std::to_string(count) + ",";
    out += to_string(a.stop);
    for (const double v : {a.p_below_range, a.p_above_range}) {
      out += ',';
      out += number_text(v);
    }
    out += ',';
    out += std::to_string(s.wall_stuck);
    out += "\n";
  }
  return out;
}

std::vector<std::filesystem::path> write_boundary_outputs(const std::filesystem::path& dir, const BoundaryData& data) {
  const std::vector<std::filesystem::path> paths = {dir / "results.h5", dir / "boundary.csv"};
  write_boundary_h5(paths[0], data);
  write_file_atomic(paths[1], boundary_csv(data));
  return paths;
}

std::vector<std::filesystem::path> write_outputs(const std::filesystem::path& dir, const SweepData& data) {
  const std::vector<std::filesystem::path> paths = {dir / "results.h5", dir / "phase_diagram.csv",
                                                    dir / "phase_diagram.svg"};
  write_results_h5(paths[0], data);
  write_file_atomic(paths[1], phase_diagram_csv(data));
  write_file_atomic(paths[2], phase_diagram_svg(data));
  if (!has_clog_rate(data)) return paths;
  const std::vector<std::filesystem::path> all = {paths[0], paths[1], paths[2], dir / "clog_rate.csv"};
  write_file_atomic(all[3], clog_rate_csv(data));
  return all;
}

}  // namespace clogmap::sweep
