#include "sweep/merge.hpp"

#include <unordered_set>

#include "config/output_paths.hpp"
#include "config/run_config_json.hpp"
#include "sweep/boundary.hpp"
#include "sweep/driver.hpp"
#include "sweep/folder.hpp"
#include "sweep/hash.hpp"

namespace clogmap::sweep {

namespace fs = std::filesystem;
using config::InputError;

std::size_t merge_sweeps(const fs::path& out, const std::vector<fs::path>& inputs) {
  if (inputs.empty()) throw InputError("inputs", "give at least one sweep folder to merge");
  // The shards of one search may hold it extended to different stops (a shard whose points had
  // all stopped need not run again): the join is the most extended of them and of out's.
  SweepSpec spec = load_spec((inputs.front() / kSpecFile).string());
  std::string spec_of = inputs.front().string();
  const auto widen = [&](const SweepSpec& other, const std::string& where) {
    if (other.hash == spec.hash) return;
    const SearchSettings &a = spec.boundary->settings, &b = other.boundary->settings;
    if (b.max_runs >= a.max_runs && b.relative_precision <= a.relative_precision) {
      spec = other;
      spec_of = where;
    } else if (b.max_runs > a.max_runs || b.relative_precision < a.relative_precision) {
      throw InputError(where, "extends the search of " + spec_of + " another way (max_runs_per_point " +
                                  std::to_string(b.max_runs) + " and relative_precision " +
                                  value_text(json(b.relative_precision)) + ", there " + std::to_string(a.max_runs) +
                                  " and " + value_text(json(a.relative_precision)) +
                                  "): extend every shard to the same spec");
    }
  };
  for (const fs::path& in : inputs) {
    const SweepSpec other = load_spec((in / kSpecFile).string());
    if (other.identity != spec.identity)
      throw InputError(in.string(),
                       "holds spec " + other.hash + ", not " + spec.hash + " of " + inputs.front().string());
    widen(other, in.string());
    if (!fs::exists(in / kJournalFile)) throw InputError(in.string(), "has no journal");
  }
  std::error_code ec;
  if (fs::exists(out / kSpecFile, ec)) {
    // A folder holding another sweep, or no valid spec, is check_directory's to refuse.
    try {
      const SweepSpec held = load_spec((out / kSpecFile).string());
      if (held.identity == spec.identity) widen(held, out.string());
    } catch (const InputError&) {
    }
  }
  const TaskSet tasks = expand_tasks(spec);
  const HeldSweep held = check_directory(spec, out, /*restart=*/false, /*resume=*/false, /*restart_available=*/false);
  config::prepare_output_directory("--out", out);
  const DirectoryLock lock(out);
  claim_folder(spec, out, held);
  std::size_t recorded = 0;
  if (spec.boundary) {
    // Every input's records pooled (ours first), the search replayed over them, and the
    // records it uses that out lacks appended.
    std::vector<json> pooled = journal_records(out);
    const std::size_t ours = pooled.size();
    for (const fs::path& in : inputs)
      for (json& r : read_journal(in / kJournalFile).records) pooled.push_back(std::move(r));
    const BoundaryPlan plan = plan_boundary(spec, tasks, pooled);
    std::unordered_set<std::string> have;
    for (std::size_t i = 0; i < ours; ++i) have.insert(pooled[i].value("id", std::string()));
    {
      Journal journal(out / kJournalFile, spec.identity, json::object(), {spec.hash});
      for (const PointSearch& p : plan.points)
        for (const BoundaryRun& run : p.runs)
          if (!run.record.is_null() && have.count(hex64(run.task.id)) == 0) journal.append(run.record);
    }
    if (plan.complete()) write_sweep_outputs(spec, tasks, out);
    return plan.recorded();
  }
  {
    Journal journal(out / kJournalFile, spec.hash);
    std::vector<json> have = records_by_task(tasks, journal.records());
    for (const fs::path& in : inputs) {
      const std::vector<json> theirs = records_by_task(tasks, read_journal(in / kJournalFile).records);
      for (std::size_t i = 0; i < theirs.size(); ++i)
        if (have[i].is_null() && !theirs[i].is_null()) {
          journal.append(theirs[i]);
          have[i] = theirs[i];
        }
    }
    for (const json& r : have) recorded += r.is_null() ? 0 : 1;
  }
  if (recorded == tasks.tasks.size()) write_sweep_outputs(spec, tasks, out);
  return recorded;
}

Completion sweep_completion(const SweepSpec& spec, const TaskSet& tasks, const fs::path& dir) {
  Completion c;
  if (spec.boundary) {
    const BoundaryPlan plan = plan_boundary(spec, tasks, journal_records(dir));
    c.recorded = plan.recorded();
    c.total = c.recorded + plan.pending().size();
    c.complete = plan.complete();
    return c;
  }
  for (const json& r : records_by_task(tasks, journal_records(dir))) c.recorded += r.is_null() ? 0 : 1;
  c.total = tasks.tasks.size();
  c.complete = c.recorded == c.total;
  return c;
}

}  // namespace clogmap::sweep
