#include "sweep/cluster.hpp"

#include <algorithm>
#include <cstdio>

#include "config/run_config_json.hpp"
#include "sweep/boundary.hpp"
#include "sweep/folder.hpp"
#include "sweep/task_status.hpp"

namespace clogmap::sweep {

namespace fs = std::filesystem;

std::string shard_folder_name(std::size_t k, std::size_t n) {
  return "shard-" + std::to_string(k) + "-of-" + std::to_string(n);
}

void write_shard_count(const fs::path& dir, std::size_t shards) {
  write_file_atomic(dir / "slurm" / "shards.json", json({{"shards", shards}}).dump() + "\n");
}

std::optional<std::size_t> shard_count_in(const fs::path& dir) {
  std::optional<std::size_t> count;
  std::error_code ec;
  if (fs::exists(dir / "slurm" / "shards.json", ec)) {
    const json saved = config::read_json_file((dir / "slurm" / "shards.json").string());
    if (!saved.is_object() || !saved.value("shards", json()).is_number_unsigned() || saved["shards"] == 0)
      throw config::InputError((dir / "slurm" / "shards.json").string(), "expected {\"shards\": N}");
    count = saved["shards"].get<std::size_t>();
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_directory(ec)) continue;
    unsigned long k = 0, n = 0;
    char rest = 0;
    const std::string name = entry.path().filename().string();
    if (std::sscanf(name.c_str(), "shard-%lu-of-%lu%c", &k, &n, &rest) != 2 || k < 1 || k > n) continue;
    if (name != shard_folder_name(k, n)) continue;  // leading zeros, signs: not ours
    if (count && *count != n)
      throw config::InputError("--out", dir.string() + " holds shard folders of " + std::to_string(*count) +
                                            " and of " + std::to_string(n) + " shards");
    count = n;
  }
  return count;
}

namespace {

// A finished run's wall time over the cost the model expected for it.
void add_ratio(std::vector<double>& ratios, const json& record, double expected_cost_s) {
  const json& result = record.value("result", json());
  if (result.is_object() && result.value("wall_time_s", json()).is_number() && expected_cost_s > 0)
    ratios.push_back(result["wall_time_s"].get<double>() / expected_cost_s);
}

// A boundary search's shards hold outer points: a point is done when its search has stopped,
// and what is left of it is its unspent budget, run in rounds of `batch`.
void boundary_progress(const SweepSpec& spec, const TaskSet& outer, const std::vector<std::size_t>& shard_of,
                       ClusterProgress& out, std::vector<double>& ratios) {
  const BoundaryPlan plan = plan_boundary(spec, outer, out.found);
  const SearchSettings& settings = spec.boundary->settings;
  const auto budget = static_cast<std::size_t>(settings.max_runs);
  for (const Task& t : outer.tasks) {
    ShardProgress& s = out.shards[shard_of[t.index]];
    const PointSearch& search = plan.points[t.index];
    ++s.tasks;
    s.cost_s += static_cast<double>(budget) * t.expected_cost_s;
    s.failed += search.unstable + search.failed;
    for (const BoundaryRun& run : search.runs)
      if (!run.record.is_null()) add_ratio(ratios, run.record, run.task.expected_cost_s);
    if (search.done()) {
      ++s.done;
      continue;
    }
    const std::size_t left = budget - std::min(budget, search.recorded());
    const std::size_t rounds_left = (left + static_cast<std::size_t>(settings.batch) - 1) / settings.batch;
    s.pending_cost_s += static_cast<double>(left) * t.expected_cost_s;
    s.runs_pending += left;
    if (left > 0) s.longest_pending_run_s = std::max(s.longest_pending_run_s, t.expected_cost_s);
    s.longest_pending_s = std::max(s.longest_pending_s, static_cast<double>(rounds_left) * t.expected_cost_s);
  }
}

}  // namespace

ClusterProgress cluster_progress(const SweepSpec& spec, const TaskSet& tasks, const fs::path& dir,
                                 std::size_t shards) {
  std::vector<json> found = read_journal(dir / kJournalFile).records;
  std::vector<bool> started(shards, false);
  for (std::size_t k = 1; k <= shards; ++k) {
    const fs::path journal = dir / shard_folder_name(k, shards) / kJournalFile;
    std::error_code ec;
    if (!fs::exists(journal, ec)) continue;
    started[k - 1] = true;
    const std::vector<json> theirs = read_journal(journal).records;
    found.insert(found.end(), theirs.begin(), theirs.end());
  }
  ClusterProgress out = progress_of_records(spec, tasks, std::move(found), shards);
  for (std::size_t k = 0; k < shards; ++k) out.shards[k].started = started[k];
  return out;
}

ClusterProgress progress_of_records(const SweepSpec& spec, const TaskSet& tasks, std::vector<json> found,
                                    std::size_t shards) {
  ClusterProgress out;
  out.found = std::move(found);
  const std::vector<std::size_t> shard_of = task_shards(tasks, shards);
  out.shards.resize(shards);
  std::vector<double> ratios;
  for (std::size_t k = 0; k < shards; ++k) out.shards[k].shard = k + 1;
  if (spec.boundary) {
    boundary_progress(spec, tasks, shard_of, out, ratios);
  } else {
    const std::vector<json> records = records_by_task(tasks, out.found);
    for (const Task& t : tasks.tasks) {
      ShardProgress& s = out.shards[shard_of[t.index]];
      ++s.tasks;
      s.cost_s += t.expected_cost_s;
      const json& r = records[t.index];
      if (r.is_null()) {
        s.pending_cost_s += t.expected_cost_s;
        s.longest_pending_s = std::max(s.longest_pending_s, t.expected_cost_s);
        s.longest_pending_run_s = std::max(s.longest_pending_run_s, t.expected_cost_s);
        ++s.runs_pending;
        continue;
      }
      ++s.done;
      s.failed += is_failure(record_status(r)) ? 1 : 0;
      add_ratio(ratios, r, t.expected_cost_s);
    }
  }
  out.measured_tasks = ratios.size();
  if (ratios.size() >= 3) out.measured_over_expected = *std::max_element(ratios.begin(), ratios.end());
  return out;
}

}  // namespace clogmap::sweep
