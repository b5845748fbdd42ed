// Writers of the sweep's outputs in DIR: results.h5, phase_diagram.csv, phase_diagram.svg (a
// boundary search: results.h5 and boundary.csv).
// All derive from journal records alone and contain no wall-clock data, so they are
// bit-identical whatever the thread count or resume history.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sweep/aggregate.hpp"
#include "sweep/spec.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::sweep {

struct SweepData {
  const SweepSpec& spec;
  const TaskSet& tasks;
  const std::vector<json>& records;  // by task index; null where missing
  const Aggregate& aggregate;
};

struct BoundaryPlan;
struct LawFit;
struct BoundaryData {
  const SweepSpec& spec;
  const TaskSet& outer;  // the outer grid points
  const BoundaryPlan& plan;
  const std::vector<LawFit>& law;
};

// Unit of a run-config key from its suffix (gravity_G -> "G", orifice_m -> "m", ...).
std::string units_of_key(const std::string& dotted_path);

// Shortest round-trip decimal text of a double (std::to_chars); "" for a missing value.
std::string number_text(double value);

std::string phase_diagram_csv(const SweepData& data);  // output_csv.cpp
// Whether any grid point has recirculating runs (a clog-rate estimate), and clog_rate.csv: one
// row per grid point, its axis values, then /clog_rate's columns (schemas/results.md).
bool has_clog_rate(const SweepData& data);
std::string clog_rate_csv(const SweepData& data);  // output_csv.cpp
std::string phase_diagram_svg(const SweepData& data);  // output_svg.cpp
// Writes an HDF5 file at path (via a temporary name and rename).  output_hdf5.cpp
void write_results_h5(const std::filesystem::path& path, const SweepData& data);

// All three, each atomically, and clog_rate.csv when has_clog_rate. Returns the paths written.
std::vector<std::filesystem::path> write_outputs(const std::filesystem::path& dir, const SweepData& data);

// A boundary search's outputs: boundary.csv (one row per outer point) and results.h5.
std::string boundary_csv(const BoundaryData& data);  // output_csv.cpp
void write_boundary_h5(const std::filesystem::path& path, const BoundaryData& data);  // output_hdf5.cpp
std::vector<std::filesystem::path> write_boundary_outputs(const std::filesystem::path& dir, const BoundaryData& data);

}  // namespace clogmap::sweep
