// results.h5 (layout in schemas/results.md): the only file that includes hdf5.h. C API behind
// a small RAII handle, used from one thread; object timestamps off so equal content gives
// equal bytes.
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "config/material_label.hpp"
#include "config/run_config_json.hpp"
#include "config/size_table.hpp"
#include "engine/config.hpp"
#include "engine/recirculation.hpp"
#include "sweep/boundary.hpp"
#include "sweep/hash.hpp"
#include "sweep/journal.hpp"
#include "sweep/output.hpp"
#include "sweep/task_status.hpp"
#include "source_revision.hpp"

namespace clogmap::sweep {
namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();  // null in the JSON

class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: cannot " + what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  operator hid_t() const { return id_; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: cannot " + what);
}

Handle utf8_string_type() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(type, H5T_VARIABLE), "set string size");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "set UTF-8");
  return type;
}

void string_attribute(hid_t object, const char* name, const std::string& value) {
  const Handle type = utf8_string_type();
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create scalar space");
  const Handle attr(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    std::string("create attribute ") + name);
  const char* text = value.c_str();
  check(H5Awrite(attr, type, &text), std::string("write attribute ") + name);
}

class Writer {
 public:
  // The file is built in memory (core driver, no backing store) and taken out as one image,
  // so it reaches the disk through the same temp-name + fsync + rename as every output.
  Writer()
      : fapl_(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create file access list"),
        gcpl_(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "create group list"),
        dcpl_(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create dataset list") {
    check(H5Pset_fapl_core(fapl_, 1 << 20, /*backing_store=*/false), "select the core driver");
    check(H5Pset_obj_track_times(gcpl_, false), "disable group times");
    check(H5Pset_obj_track_times(dcpl_, false), "disable dataset times");
    file_ = H5Fcreate("results.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl_);
    if (file_ < 0) throw std::runtime_error("HDF5: cannot create an in-memory file");
    root_ = H5Gopen2(file_, "/", H5P_DEFAULT);
    if (root_ < 0) throw std::runtime_error("HDF5: cannot open /");
  }
  ~Writer() {
    if (root_ >= 0) H5Gclose(root_);
    if (file_ >= 0) H5Fclose(file_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  std::string image() {
    groups_.clear();
    check(H5Gclose(root_), "close /");
    root_ = -1;
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flush");
    const ssize_t size = H5Fget_file_image(file_, nullptr, 0);
    if (size < 0) throw std::runtime_error("HDF5: cannot size the file image");
    std::string bytes(static_cast<std::size_t>(size), '\0');
    if (H5Fget_file_image(file_, bytes.data(), bytes.size()) != size)
      throw std::runtime_error("HDF5: cannot copy the file image");
    check(H5Fclose(file_), "close file");
    file_ = -1;
    return bytes;
  }

  hid_t root() const { return root_; }

  // Groups live until the file closes; HDF5 keeps them open through the returned id.
  hid_t group(hid_t parent, const char* name) {
    groups_.emplace_back(std::make_unique<Handle>(H5Gcreate2(parent, name, H5P_DEFAULT, gcpl_, H5P_DEFAULT), H5Gclose,
                                                  std::string("create group ") + name));
    return *groups_.back();
  }

  void doubles(hid_t parent, const std::string& name, const std::vector<double>& values, const std::string& units,
               hsize_t columns = 0) {
    write(parent, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(), values.size(), units, columns);
  }
  void uints(hid_t parent, const std::string& name, const std::vector<std::uint64_t>& values, const std::string& units,
             hsize_t columns = 0) {
    write(parent, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, values.data(), values.size(), units, columns);
  }
  void strings(hid_t parent, const std::string& name, const std::vector<std::string>& values) {
    std::vector<const char*> pointers;
    for (const std::string& s : values) pointers.push_back(s.c_str());
    const Handle type = utf8_string_type();
    write(parent, name, type, type, pointers.data(), pointers.size(), "none", 0);
  }

 private:
  void write(hid_t parent, const std::string& name, hid_t file_type, hid_t memory_type, const void* data,
             std::size_t count, const std::string& units, hsize_t columns) {
    hsize_t dims[2] = {static_cast<hsize_t>(count), 0};
    int rank = 1;
    if (columns > 0) {
      dims[0] = count / columns;
      dims[1] = columns;
      rank = 2;
    }
    const Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "create space for " + name);
    const Handle set(H5Dcreate2(parent, name.c_str(), file_type, space, H5P_DEFAULT, dcpl_, H5P_DEFAULT), H5Dclose,
                     "create dataset " + name);
    if (count > 0) check(H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + name);
    string_attribute(set, "units", units);
  }

  Handle fapl_, gcpl_, dcpl_;
  hid_t file_ = -1, root_ = -1;
  std::vector<std::unique_ptr<Handle>> groups_;
};

double or_missing(const std::optional<double>& v) { return v ? *v : kMissing; }

// A fitted line per slice (grid boundary or boundary-search law): the columns both write.
struct LineFitColumns {
  std::vector<std::string> label;
  std::vector<double> intercept, slope, slope_stderr;
  void add(const std::string& name, const std::optional<double>& a, const std::optional<double>& s,
           const std::optional<double>& s_err) {
    label.push_back(name);
    intercept.push_back(or_missing(a));
    slope.push_back(or_missing(s));
    slope_stderr.push_back(or_missing(s_err));
  }
  void write(Writer& w, hid_t group) const {
    w.strings(group, "slice", label);
    w.doubles(group, "intercept", intercept, "1");
    w.doubles(group, "slope", slope, "1");
    w.doubles(group, "slope_stderr", slope_stderr, "1");
  }
};

double number_or_missing(const json& object, const char* key) {
  if (!object.is_object() || !object.contains(key) || !object[key].is_number()) return kMissing;
  return object[key].get<double>();
}

// An axis as a column: numbers as float64, anything else (presets, enums) as strings.
void axis_column(Writer& w, hid_t group, const Axis& axis, const std::vector<std::size_t>& which) {
  bool numeric = true;
  for (const json& v : axis.values) numeric = numeric && v.is_number();
  if (numeric) {
    std::vector<double> values;
    for (std::size_t i : which) values.push_back(axis.values[i].get<double>());
    w.doubles(group, axis.path, values, units_of_key(axis.path));
  } else {
    std::vector<std::string> values;
    for (std::size_t i : which) values.push_back(value_text(axis.values[i]));
    w.strings(group, axis.path, values);
  }
}

void histograms(Writer& w, hid_t parent, const char* name, const std::vector<PointSummary>& points,
                const PooledHistogram PointSummary::*member, const std::vector<double>& mean) {
  const hid_t g = w.group(parent, name);
  w.doubles(g, "mean", mean, "1");
  std::vector<std::uint64_t> counts, zero, below, above, samples;
  for (const PointSummary& p : points) {
    const PooledHistogram& h = p.*member;
    counts.insert(counts.end(), h.counts.begin(), h.counts.end());
    zero.push_back(h.zero);
    below.push_back(h.below);
    above.push_back(h.above);
    samples.push_back(h.samples);
  }
  w.uints(g, "counts", counts, "1", engine::BondHistogram::kBins);
  w.uints(g, "zero", zero, "1");
  w.uints(g, "below", below, "1");
  w.uints(g, "above", above, "1");
  w.uints(g, "samples", samples, "1");
}

struct TaskRow {
  const Task* task;
  const json* record;  // null json while pending
  json config;         // the run's resolved config (a search's run: its axis value set)
};

// /tasks: one row per task; only tasks with a record have a result, others are "pending".
void task_table(Writer& w, hid_t tasks, const std::vector<TaskRow>& rows) {
  constexpr std::size_t kBins = engine::ThroatProfile::kBins;
  std::vector<std::uint64_t> point, repetition, seed;
  std::vector<std::string> id, status, error;
  std::vector<std::vector<double>> observables(kObservables.size()), others(kTaskOnlyColumns.size());
  std::vector<double> throat;
  std::vector<std::uint64_t> throat_flow;
  for (const TaskRow& row : rows) {
    const Task& t = *row.task;
    const json& r = *row.record;
    point.push_back(t.point);
    repetition.push_back(static_cast<std::uint64_t>(t.repetition));
    seed.push_back(t.seed);
    id.push_back(hex64(t.id));
    status.push_back(r.is_null() ? "pending" : to_string(record_status(r)));
    error.push_back(r.is_null() ? "" : r.value("error", std::string()));
    const json& result = r.is_null() ? r : r["result"];
    for (std::size_t o = 0; o < kObservables.size(); ++o)
      observables[o].push_back(number_or_missing(result, kObservables[o].key));
    for (std::size_t o = 0; o < kTaskOnlyColumns.size(); ++o)
      others[o].push_back(number_or_missing(result, kTaskOnlyColumns[o].key));
    for (std::size_t b = 0; b < kBins; ++b) {
      double v = kMissing;
      if (result.is_object() && result.contains("throat_profile")) {
        const json& tv = result["throat_profile"]["v_m_per_s"];
        if (tv.is_array() && b < tv.size() && tv[b].is_number()) v = tv[b].get<double>();
      }
      throat.push_back(v);
    }
    throat_flow.push_back(throat_profile_is_flow(result) ? 1 : 0);
  }
  w.strings(tasks, "id", id);
  w.uints(tasks, "point", point, "1");
  w.uints(tasks, "repetition", repetition, "1");
  w.uints(tasks, "seed", seed, "1");
  w.strings(tasks, "status", status);
  w.strings(tasks, "error", error);
  for (std::size_t o = 0; o < kObservables.size(); ++o)
    w.doubles(tasks, kObservables[o].key, observables[o], kObservables[o].units);
  for (std::size_t o = 0; o < kTaskOnlyColumns.size(); ++o)
    w.doubles(tasks, kTaskOnlyColumns[o].key, others[o], kTaskOnlyColumns[o].units);
  w.doubles(tasks, "throat_v_m_per_s", throat, "m/s", kBins);
  w.uints(tasks, "throat_profile_is_flow", throat_flow, "1");
}

const json& result_of(const json& record) {
  static const json kNull;
  return record.is_object() && record.contains("result") ? record["result"] : kNull;
}

// What the figures need beyond the tables: each run's exit times (ragged, as values plus
// offsets), its |v| histogram, and from its resolved config the gravity and preset that
// label the figures.
void figure_inputs(Writer& w, hid_t tasks, const std::vector<TaskRow>& rows) {
  std::vector<double> exit_times, speed_max, gravity;
  std::vector<std::uint64_t> exit_offset{0}, speed_counts;
  std::vector<std::string> preset;
  std::size_t speed_bins = 0;
  for (const TaskRow& row : rows) {
    const json& result = result_of(*row.record);
    if (!result.is_object()) continue;
    const json h = result.value("speed_histogram", json::object());
    if (h.contains("counts") && h["counts"].is_array()) speed_bins = std::max(speed_bins, h["counts"].size());
  }
  for (const TaskRow& row : rows) {
    const json& result = result_of(*row.record);
    if (result.is_object() && result.contains("exit_times_s"))
      for (const json& v : result["exit_times_s"]) exit_times.push_back(v.get<double>());
    exit_offset.push_back(exit_times.size());
    const json h = result.is_object() ? result.value("speed_histogram", json::object()) : json::object();
    const json counts = h.value("counts", json::array());
    for (std::size_t b = 0; b < speed_bins; ++b)
      speed_counts.push_back(b < counts.size() ? counts[b].get<std::uint64_t>() : 0);
    speed_max.push_back(number_or_missing(h, "max_m_per_s"));
    gravity.push_back(row.config.at("gravity_G").get<double>());
    preset.push_back(row.config.at("preset").get<std::string>());
  }
  w.doubles(tasks, "exit_times_s", exit_times, "s");
  w.uints(tasks, "exit_times_offset", exit_offset, "1");
  if (speed_bins > 0) {
    w.uints(tasks, "speed_histogram", speed_counts, "1", speed_bins);
    w.doubles(tasks, "speed_histogram_max_m_per_s", speed_max, "m/s");
  }
  w.doubles(tasks, "gravity_G", gravity, "G (9.8 m/s^2)");
  w.strings(tasks, "preset", preset);
}

// Mean Bond number of the samples a point pools (drained, clogged and timeout runs, as the
// histograms): each run's mean weighted by its sample count; NaN without samples.
std::vector<double> pooled_bond_mean(const SweepData& d, const char* when) {
  std::vector<double> sum(d.tasks.points.size(), 0.0), samples(d.tasks.points.size(), 0.0);
  for (const Task& t : d.tasks.tasks) {
    const json& record = d.records[t.index];
    if (!record.is_object()) continue;
    if (!counts_for_clogging(record_status(record))) continue;
    const json& result = result_of(record);
    if (!result.is_object() || !result.contains("bond_number") || !result["bond_number"].contains(when)) continue;
    const json& bond = result["bond_number"][when];
    const double mean = number_or_missing(bond, "mean"), n = number_or_missing(bond, "samples");
    if (std::isnan(mean) || std::isnan(n)) continue;
    sum[t.point] += mean * n;
    samples[t.point] += n;
  }
  for (std::size_t p = 0; p < sum.size(); ++p) sum[p] = samples[p] > 0 ? sum[p] / samples[p] : kMissing;
  return sum;
}

void root_attributes(hid_t root, const SweepSpec& spec) {
  string_attribute(root, "format", "clogmap-sweep-results 1");
  string_attribute(root, "software_version", CLOGMAP_VERSION);
  string_attribute(root, "source_revision", CLOGMAP_SOURCE_REVISION);
  string_attribute(root, "model_version", engine::kModelVersion);
  string_attribute(root, "spec_name", spec.name);
  string_attribute(root, "spec_hash", spec.hash);
  string_attribute(root, "spec", spec.canonical.dump());
  // The base with its preset and every default filled in: what a reader needs of the runs' common
  // settings (the sizes of a preset, for one) without a copy of the presets and defaults. A base
  // that is valid only with its grid's values (an axis completing it) has none to write.
  try {
    const json base = config::resolve_run_json(spec.base, {}, config::InertKeys::allow);
    string_attribute(root, "base_config", base.dump());
    // The captions' words for what the runs are made of: the keys that differ from run to run are
    // the grid's axes and a search's axis.
    std::vector<std::string> varied;
    for (const Axis& axis : spec.grid) varied.push_back(axis.path);
    if (spec.boundary) varied.push_back(spec.boundary->axis);
    string_attribute(root, "material", config::describe_material(base, varied));
    // A size table as the engine draws from it (a mass or cumulative one converted), which the
    // base's own table does not say: what a reader needs for <R>.
    const engine::SizeParams& sizes = config::to_run_config(base).particles.diameter;
    if (sizes.distribution == engine::SizeDistribution::table) {
      json rows = json::array();
      for (const auto& [diameter, fraction] : config::normalised(sizes.table)) rows.push_back({diameter, fraction});
      string_attribute(root, "base_size_number_fractions", rows.dump());
    }
  } catch (const config::InputError&) {
  }
}

void grid_group(Writer& w, hid_t root, const SweepSpec& spec) {
  const hid_t grid = w.group(root, "grid");
  json order = json::array();
  for (const Axis& axis : spec.grid) {
    order.push_back(axis.path);
    std::vector<std::size_t> all(axis.values.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    axis_column(w, grid, axis, all);
  }
  string_attribute(grid, "axes", order.dump());
}

// Each axis's value at every grid point, in grid order: the first columns of a per-point group.
void point_axis_columns(Writer& w, hid_t group, const SweepData& d) {
  for (std::size_t a = 0; a < d.spec.grid.size(); ++a) {
    std::vector<std::size_t> which;
    for (const GridPoint& p : d.tasks.points) which.push_back(p.axis_index[a]);
    axis_column(w, group, d.spec.grid[a], which);
  }
}

// /clog_rate: one row per grid point (as /points), the estimates of sweep/clog_rate.hpp.
void clog_rate_group(Writer& w, hid_t root, const SweepData& d) {
  const hid_t g = w.group(root, "clog_rate");
  string_attribute(g, "mean_size",
                   "<s>: grains passing between clogs, exponential likelihood with right censoring over every "
                   "avalanche that reached arch_grains (its size beyond it), 95% likelihood-ratio interval");
  string_attribute(g, "p0",
                   "runs whose first avalanche clogged before arch_grains / runs where that is decided; 95% Wilson "
                   "interval");
  point_axis_columns(w, g, d);
  std::vector<std::uint64_t> runs, avalanches, clogs, censored, arches, decided, ks_n;
  std::vector<double> exposure, mean, lo, hi, p0, p0_lo, p0_hi, p0_excess, ks_d, ks_d_star, passes, cv;
  for (const PointSummary& s : d.aggregate.points) {
    const PointClogRate c = s.clog_rate.value_or(PointClogRate{});
    runs.push_back(c.runs);
    avalanches.push_back(c.avalanches);
    clogs.push_back(c.mean_size.clogs);
    censored.push_back(c.mean_size.censored);
    exposure.push_back(c.mean_size.exposure);
    mean.push_back(or_missing(c.mean_size.mean));
    lo.push_back(or_missing(c.mean_size.lo));
    hi.push_back(or_missing(c.mean_size.hi));
    arches.push_back(c.arches);
    decided.push_back(c.decided);
    p0.push_back(or_missing(c.p0));
    p0_lo.push_back(or_missing(c.p0_lo));
    p0_hi.push_back(or_missing(c.p0_hi));
    p0_excess.push_back(or_missing(c.p0_excess));
    ks_n.push_back(c.check.n);
    ks_d.push_back(or_missing(c.check.d));
    ks_d_star.push_back(or_missing(c.check.d_star));
    passes.push_back(c.check.passes ? (*c.check.passes ? 1.0 : 0.0) : kMissing);
    cv.push_back(or_missing(c.check.cv));
  }
  w.uints(g, "arch_grains", {static_cast<std::uint64_t>(engine::kArchAtOpeningGrains)}, "1");
  w.uints(g, "runs", runs, "1");
  w.uints(g, "avalanches", avalanches, "1");
  w.uints(g, "clogs", clogs, "1");
  w.uints(g, "censored", censored, "1");
  w.doubles(g, "exposure_grains", exposure, "1");
  w.doubles(g, "mean_size", mean, "1");
  w.doubles(g, "mean_size_lo", lo, "1");
  w.doubles(g, "mean_size_hi", hi, "1");
  w.uints(g, "arches", arches, "1");
  w.uints(g, "decided", decided, "1");
  w.doubles(g, "p0", p0, "1");
  w.doubles(g, "p0_lo", p0_lo, "1");
  w.doubles(g, "p0_hi", p0_hi, "1");
  w.doubles(g, "p0_excess", p0_excess, "1");
  w.uints(g, "ks_n", ks_n, "1");
  w.doubles(g, "ks_d", ks_d, "1");
  w.doubles(g, "ks_d_star", ks_d_star, "1");
  w.doubles(g, "ks_passes", passes, "1 (1: D* below its 5% critical value 1.094, 0: above, NaN: fewer than 5 clogs)");
  w.doubles(g, "size_cv", cv, "1");
}

std::string file_image(const SweepData& d) {
  Writer w;
  const hid_t root = w.root();
  root_attributes(root, d.spec);
  string_attribute(root, "clog_probability",
                   "clogged / (drained + clogged + timeout + wall_stuck); unstable and failed runs are excluded; "
                   "95% Wilson score interval");

  constexpr std::size_t kBins = engine::ThroatProfile::kBins;

  grid_group(w, root, d.spec);

  // Per task, in task order. Only tasks with a record have a result; others are "pending".
  {
    std::vector<TaskRow> rows;
    for (const Task& t : d.tasks.tasks) rows.push_back({&t, &d.records[t.index], d.tasks.run_config(t)});
    const hid_t tasks = w.group(root, "tasks");
    task_table(w, tasks, rows);
    figure_inputs(w, tasks, rows);
  }

  const hid_t points = w.group(root, "points");
  {
    point_axis_columns(w, points, d);
    std::vector<std::uint64_t> counts[7];
    std::vector<double> p, lo, hi;
    std::vector<std::vector<double>> mean(kObservables.size()), sd(kObservables.size());
    std::vector<std::uint64_t> n_runs;
    std::vector<double> ledger[3], overlap;
    for (const PointSummary& s : d.aggregate.points) {
      ledger[0].push_back(s.particle_steps.fill);
      ledger[1].push_back(s.particle_steps.discharge);
      ledger[2].push_back(s.particle_steps.tail);
      overlap.push_back(or_missing(s.max_overlap_ratio_seen));
      counts[0].push_back(s.recorded);
      counts[1].push_back(s.drained);
      counts[2].push_back(s.clogged);
      counts[3].push_back(s.timeout);
      counts[4].push_back(s.unstable);
      counts[5].push_back(s.failed);
      counts[6].push_back(s.wall_stuck);
      p.push_back(or_missing(s.clog_probability));
      lo.push_back(or_missing(s.clog_probability_lo));
      hi.push_back(or_missing(s.clog_probability_hi));
      for (std::size_t o = 0; o < kObservables.size(); ++o) {
        mean[o].push_back(or_missing(s.observables[o].mean));
        sd[o].push_back(or_missing(s.observables[o].std));
      }
    }
    const char* count_names[7] = {"repetitions", "drained", "clogged", "timeout", "unstable", "failed", "wall_stuck"};
    for (int c = 0; c < 7; ++c) w.uints(points, count_names[c], counts[c], "1");
    w.doubles(points, "clog_probability", p, "1");
    w.doubles(points, "clog_probability_lo", lo, "1");
    w.doubles(points, "clog_probability_hi", hi, "1");
    for (std::size_t o = 0; o < kObservables.size(); ++o) {
      w.doubles(points, std::string(kObservables[o].key) + "_mean", mean[o], kObservables[o].units);
      w.doubles(points, std::string(kObservables[o].key) + "_std", sd[o], kObservables[o].units);
    }
    for (std::size_t k = 0; k < kLedgerKeys.size(); ++k) w.doubles(points, kLedgerKeys[k], ledger[k], "1");
    w.doubles(points, "max_overlap_ratio_seen", overlap, "1");

    const hid_t profile = w.group(points, "throat_profile");
    std::vector<double> x(d.aggregate.throat_x_m.begin(), d.aggregate.throat_x_m.end()), vm, vs;
    std::vector<std::uint64_t> runs, column_runs;
    for (const PointSummary& s : d.aggregate.points) {
      column_runs.push_back(s.throat_column_runs);
      for (const Stat& b : s.throat_v) {
        vm.push_back(or_missing(b.mean));
        vs.push_back(or_missing(b.std));
        runs.push_back(b.n);
      }
    }
    w.doubles(profile, "x_m", x, "m");
    // The same bins as tenths of the orifice, whatever the point's D (engine/observe.cpp):
    // x_m is the first run's, so only this one places the bins of a grid over the orifice.
    std::vector<double> x_over_d;
    for (std::size_t b = 0; b < kBins; ++b) x_over_d.push_back(-0.5 + (static_cast<double>(b) + 0.5) / kBins);
    w.doubles(profile, "x_over_D", x_over_d, "1");
    w.doubles(profile, "v_mean_m_per_s", vm, "m/s", kBins);
    w.doubles(profile, "v_std_m_per_s", vs, "m/s", kBins);
    w.uints(profile, "runs", runs, "1", kBins);
    w.uints(profile, "column_runs", column_runs, "1");

    const hid_t bond = w.group(points, "bond_number");
    std::vector<double> edges;
    for (int b = 0; b <= engine::BondHistogram::kBins; ++b)
      edges.push_back(std::pow(
          10.0, engine::BondHistogram::kLog10Min + static_cast<double>(b) / engine::BondHistogram::kBinsPerDecade));
    w.doubles(bond, "bin_edges", edges, "1");
    histograms(w, bond, "at_plug_removal", d.aggregate.points, &PointSummary::bond_at_plug_removal,
               pooled_bond_mean(d, "at_plug_removal"));
    histograms(w, bond, "during_flow", d.aggregate.points, &PointSummary::bond_during_flow,
               pooled_bond_mean(d, "during_flow"));
  }

  if (has_clog_rate(d)) clog_rate_group(w, root, d);

  if (!d.aggregate.slices.empty()) {
    const hid_t boundary = w.group(root, "boundary");
    string_attribute(boundary, "equation",
                     "log10(phi_c / (N/m)) = intercept + slope * log10(g / G), through the P_clog = 0.5 crossings");
    LineFitColumns fits;
    std::vector<double> cg, cphi;
    std::vector<std::uint64_t> n, cslice;
    for (std::size_t s = 0; s < d.aggregate.slices.size(); ++s) {
      const BoundaryFit& f = d.aggregate.slices[s].fit;
      fits.add(d.aggregate.slices[s].label, f.intercept, f.slope, f.slope_stderr);
      n.push_back(f.g.size());
      for (std::size_t i = 0; i < f.g.size(); ++i) {
        cslice.push_back(s);
        cg.push_back(f.g[i]);
        cphi.push_back(f.phi_c[i]);
      }
    }
    fits.write(w, boundary);
    w.uints(boundary, "crossings", n, "1");
    w.uints(boundary, "crossing_slice", cslice, "1");
    w.doubles(boundary, "crossing_gravity_G", cg, "G (9.8 m/s^2)");
    w.doubles(boundary, "crossing_cohesion_N_per_m", cphi, "N/m");
  }
  return w.image();
}


// The joint strategy's model (sweep/joint_search.hpp), beside /boundary's per-point posteriors.
void joint_group(Writer& w, hid_t root, const BoundaryData& d, const std::string& axis_units) {
  const JointSummary& j = *d.plan.joint;
  const BoundarySpec& b = *d.spec.boundary;
  const bool log = b.settings.scale == AxisScale::log;
  const std::string u = log ? "ln(" + b.axis + " / (" + axis_units + "))" : b.axis + " [" + axis_units + "]";
  const std::string along = d.spec.grid[0].path;
  const hid_t g = w.group(root, "boundary_joint");
  string_attribute(g, "model",
                   "P(clog) = 1 / (1 + exp(-(sign (u - c(v)) / w(v) + logit(probability)))), u = " + u +
                       ", v = (ln(" + along + ") - v_mid) / v_half, c(v) = a0 + a1 v + a2 v^2, ln w(v) = b0 + b1 v; "
                       "penalised maximum likelihood over every run of the search (docs/boundary.md)");
  string_attribute(g, "critical",
                   "c(v) at each outer point and its 95% interval c +- 1.96 sqrt(var c + discrepancy_variance), in " +
                       axis_units + "; an end beyond the searched range is NaN");
  string_attribute(g, "lack_of_fit",
                   "2 (ln L of every point fitted alone (its own centre and width) - ln L of the joint model), "
                   "chi-square with lack_of_fit_dof degrees of freedom; accepted when fitted and p >= 0.05");
  string_attribute(g, "pooled",
                   "partial pooling, what each point reports: its own runs' posterior of the centre times the normal "
                   "that the other points imply at its v (a curve of degree pooled_degree in v through their centres, "
                   "plus a scatter N(0, tau^2)), tau integrated over its posterior; pooled_critical is the median, "
                   "pooled_critical_lo/hi the 95% interval, in " +
                       axis_units + "; NaN beyond the range or before the point has a pooled posterior");
  std::vector<double> critical, lo, hi, width, pooled_c, pooled_lo, pooled_hi;
  std::vector<std::uint64_t> from_joint;
  for (std::size_t p = 0; p < d.plan.points.size(); ++p) {
    pooled_c.push_back(p < j.pooled_critical.size() ? or_missing(j.pooled_critical[p]) : or_missing(std::nullopt));
    pooled_lo.push_back(p < j.pooled_lo.size() ? or_missing(j.pooled_lo[p]) : or_missing(std::nullopt));
    pooled_hi.push_back(p < j.pooled_hi.size() ? or_missing(j.pooled_hi[p]) : or_missing(std::nullopt));
    critical.push_back(or_missing(j.critical[p]));
    lo.push_back(or_missing(j.critical_lo[p]));
    hi.push_back(or_missing(j.critical_hi[p]));
    width.push_back(j.width[p]);
    from_joint.push_back(d.plan.reported[p].from_joint ? 1 : 0);
  }
  w.doubles(g, "critical", critical, axis_units);
  w.doubles(g, "critical_lo", lo, axis_units);
  w.doubles(g, "critical_hi", hi, axis_units);
  w.doubles(g, "width", width, log ? "1 (in ln of the axis)" : axis_units);
  w.uints(g, "reports_joint", from_joint, "1 (1: the point reports its pooled interval, 0: its own posterior's)");
  w.doubles(g, "pooled_critical", pooled_c, axis_units);
  w.doubles(g, "pooled_critical_lo", pooled_lo, axis_units);
  w.doubles(g, "pooled_critical_hi", pooled_hi, axis_units);
  w.doubles(g, "tau", {j.tau}, log ? "1 (ln of the axis)" : axis_units);
  w.doubles(g, "tau_sd", {j.tau_sd}, log ? "1 (ln of the axis)" : axis_units);
  w.uints(g, "pooled_degree", {static_cast<std::uint64_t>(j.pooled_degree)}, "1");
  w.uints(g, "fitted", {j.fitted ? 1u : 0u}, "1");
  w.uints(g, "accepted", {j.accepted ? 1u : 0u}, "1");
  w.doubles(g, "lack_of_fit_statistic", {j.lack_of_fit_statistic}, "1");
  w.doubles(g, "lack_of_fit_dof", {j.lack_of_fit_dof}, "1");
  w.doubles(g, "lack_of_fit_p", {j.lack_of_fit_p}, "1");
  w.doubles(g, "discrepancy_variance", {j.discrepancy_variance}, log ? "1 (ln of the axis, squared)" : axis_units + "^2");
  w.doubles(g, "v_mid", {j.v_mid}, "1 (ln of " + along + ")");
  w.doubles(g, "v_half", {j.v_half}, "1 (ln of " + along + ")");
  std::vector<double> coefficients, covariance;
  if (j.fitted) {
    for (Eigen::Index k = 0; k < j.fit.coefficients.size(); ++k) coefficients.push_back(j.fit.coefficients[k]);
    for (Eigen::Index r = 0; r < j.fit.covariance.rows(); ++r)
      for (Eigen::Index c = 0; c < j.fit.covariance.cols(); ++c) covariance.push_back(j.fit.covariance(r, c));
  }
  w.doubles(g, "coefficients", coefficients, "a0, a1, a2 in u; b0, b1 in ln(u units)");
  w.doubles(g, "covariance", covariance, "over the coefficients (rows and columns in their order), their units' products",
            j.fitted ? static_cast<hsize_t>(j.fit.coefficients.size()) : 0);
  w.doubles(g, "sign", {static_cast<double>(j.fit.shape.sign)}, "1 (+1: clogs above the centre)");
}

// A boundary search: /grid (outer axes), /tasks (every run), /boundary (per outer point, per
// run, and the fitted law).
std::string boundary_image(const BoundaryData& d) {
  Writer w;
  const hid_t root = w.root();
  root_attributes(root, d.spec);
  grid_group(w, root, d.spec);
  const BoundarySpec& b = *d.spec.boundary;
  const std::string axis_units = units_of_key(b.axis);

  std::vector<TaskRow> rows;
  std::vector<std::uint64_t> run_point, run_round;
  std::vector<double> run_value;
  std::vector<std::string> run_status;
  for (const PointSearch& p : d.plan.points)
    for (const BoundaryRun& r : p.runs) {
      rows.push_back({&r.task, &r.record, r.resolved});
      run_point.push_back(r.task.point);
      run_round.push_back(r.round);
      run_value.push_back(r.value);
      run_status.push_back(r.record.is_null() ? "pending" : to_string(record_status(r.record)));
    }
  const hid_t tasks = w.group(root, "tasks");
  task_table(w, tasks, rows);
  figure_inputs(w, tasks, rows);  // the same per-run figure inputs as a grid sweep's
  if (b.axis != "gravity_G") w.doubles(tasks, b.axis, run_value, axis_units);

  const hid_t g = w.group(root, "boundary");
  string_attribute(g, "axis", b.axis);
  string_attribute(g, "axis_units", axis_units);
  string_attribute(g, "scale", b.settings.scale == AxisScale::log ? "log" : "linear");
  string_attribute(g, "definition",
                   "critical: the axis value where P(clog) = probability (spec boundary.probability); posterior "
                   "median and equal-tailed 95% interval of a logistic model with unknown centre, width and "
                   "direction (docs/boundary.md); an interval end beyond the searched range is NaN");
  for (std::size_t a = 0; a < d.spec.grid.size(); ++a) {
    std::vector<std::size_t> which;
    for (const GridPoint& p : d.outer.points) which.push_back(p.axis_index[a]);
    axis_column(w, g, d.spec.grid[a], which);
  }
  std::vector<double> critical, lo, hi, width, below, above;
  std::vector<std::uint64_t> runs, rounds, clogged, drained, wall_stuck, other;
  std::vector<std::string> stop;
  for (const PointSearch& p : d.plan.points) {
    critical.push_back(or_missing(p.assessment.critical));
    lo.push_back(or_missing(p.assessment.critical_lo));
    hi.push_back(or_missing(p.assessment.critical_hi));
    width.push_back(p.assessment.width);
    below.push_back(p.assessment.p_below_range);
    above.push_back(p.assessment.p_above_range);
    runs.push_back(p.recorded());
    rounds.push_back(p.rounds);
    clogged.push_back(p.clogged);
    drained.push_back(p.drained);
    wall_stuck.push_back(p.wall_stuck);
    other.push_back(p.other);
    stop.push_back(to_string(p.assessment.stop));
  }
  w.doubles(g, "critical", critical, axis_units);
  w.doubles(g, "critical_lo", lo, axis_units);
  w.doubles(g, "critical_hi", hi, axis_units);
  w.doubles(g, "width", width, b.settings.scale == AxisScale::log ? "1 (in ln of the axis)" : axis_units);
  w.uints(g, "runs", runs, "1");
  w.uints(g, "rounds", rounds, "1");
  w.uints(g, "clogged", clogged, "1");
  w.uints(g, "drained", drained, "1");
  w.uints(g, "wall_stuck", wall_stuck, "1");
  w.uints(g, "other", other, "1");
  w.strings(g, "stop_reason", stop);
  w.doubles(g, "p_below_range", below, "1");
  w.doubles(g, "p_above_range", above, "1");
  w.uints(g, "run_point", run_point, "1");
  w.uints(g, "run_round", run_round, "1");
  w.doubles(g, "run_value", run_value, axis_units);
  w.strings(g, "run_status", run_status);

  const hid_t law = w.group(g, "law");
  string_attribute(law, "equation",
                   "log10(critical / (" + axis_units +
                       ")) = intercept + slope * log10(g / G), weighted least squares over the outer points "
                       "with a critical value and both interval ends (sigma from the 95% interval in log10); "
                       "slope_stderr from the intervals, times sqrt(reduced_chi2) when that exceeds 1 (needs "
                       ">= 3 points); empty without a gravity_G outer axis");
  LineFitColumns fits;
  std::vector<double> chi2;
  std::vector<std::uint64_t> n;
  for (const LawFit& f : d.law) {
    fits.add(f.label, f.intercept, f.slope, f.slope_stderr);
    chi2.push_back(or_missing(f.reduced_chi2));
    n.push_back(f.points.size());
  }
  fits.write(w, law);
  w.doubles(law, "reduced_chi2", chi2, "1");
  w.uints(law, "points", n, "1");
  if (d.plan.joint) joint_group(w, root, d, axis_units);
  return w.image();
}
}  // namespace

void write_results_h5(const std::filesystem::path& path, const SweepData& data) {
  write_file_atomic(path, file_image(data));
}

void write_boundary_h5(const std::filesystem::path& path, const BoundaryData& data) {
  write_file_atomic(path, boundary_image(data));
}

}  // namespace clogmap::sweep
