#include "sweep/driver.hpp"

#include <chrono>
#include <map>
#include <unordered_map>

#include "config/output_paths.hpp"
#include "config/run_config_json.hpp"
#include "sweep/aggregate.hpp"
#include "sweep/boundary.hpp"
#include "sweep/checkpoint.hpp"
#include "sweep/output.hpp"
#include "sweep/task_status.hpp"

namespace clogmap::sweep {
namespace {

namespace fs = std::filesystem;
using config::InputError;

void add_report(SchedulerReport& into, const SchedulerReport& round) {
  into.finished += round.finished;
  into.failed += round.failed;
  into.cancelled = into.cancelled || round.cancelled;
  into.elapsed_s += round.elapsed_s;
  into.journal_s += round.journal_s;
  into.busy_s += round.busy_s;
  into.particle_steps += round.particle_steps;
}

// Where a search stands, for its progress line: the runs its budget allows (a stopped point:
// the runs it recorded), "round R, points: ..." and the expected cost of the budget beyond the
// pending runs (each searching point's remaining runs at the mean expected cost of its runs).
struct SearchProgress {
  std::size_t budget = 0;
  std::string context;
  double cost_after_s = 0.0;
};

template <typename InShard>
SearchProgress search_progress(const SweepSpec& spec, const BoundaryPlan& plan, const InShard& in_shard) {
  SearchProgress out;
  const std::size_t max_runs = static_cast<std::size_t>(spec.boundary->settings.max_runs);
  std::map<std::string, std::size_t> states;
  std::size_t round = 0;
  for (std::size_t p = 0; p < plan.points.size(); ++p) {
    if (!in_shard(p)) continue;
    const PointSearch& s = plan.points[p];
    ++states[s.done() ? to_string(s.assessment.stop) : std::string("searching")];
    out.budget += s.done() ? s.recorded() : std::max(max_runs, s.runs.size());
    if (s.done() || s.runs.empty()) continue;
    round = std::max(round, s.rounds);
    double cost = 0;
    for (const BoundaryRun& run : s.runs) cost += run.task.expected_cost_s;
    if (max_runs > s.runs.size())
      out.cost_after_s += static_cast<double>(max_runs - s.runs.size()) * cost / static_cast<double>(s.runs.size());
  }
  out.context = "round " + std::to_string(round) + ", points:";
  for (const auto& [state, count] : states) {  // appended piece by piece: GCC 12's -Wrestrict misfires on a chain
    out.context += ' ';
    out.context += std::to_string(count);
    out.context += ' ';
    out.context += state;
  }
  return out;
}

// The boundary search's rounds: plan from the journal, farm out the pending runs (of every
// outer point at once), re-read the journal, plan again, until every point (of the shard) has
// stopped. Each plan sees only journalled records, so an interrupted search resumes exactly.
void run_rounds(const SweepSpec& spec, const TaskSet& outer, const SweepOptions& options, Journal& journal,
                SweepOutcome& outcome) {
  BoundaryPlan plan = plan_boundary(spec, outer, journal.records());
  outcome.foreign = plan.foreign;
  // Shards by outer point: a point's whole search in one shard, the points balanced by their
  // runs' expected cost (the outer grid holds one task per point).
  const std::vector<std::size_t> shard_of = task_shards(outer, options.shard_count);
  const auto in_shard = [&](std::size_t point) { return shard_of[point] == options.shard_index; };
  const auto shard_counts = [&](std::size_t& recorded, std::size_t& failed, std::size_t& planned) {
    recorded = failed = planned = 0;
    for (std::size_t p = 0; p < plan.points.size(); ++p) {
      if (!in_shard(p)) continue;
      recorded += plan.points[p].recorded();
      failed += plan.points[p].unstable + plan.points[p].failed;
      planned += plan.points[p].runs.size();
    }
  };
  std::size_t failed_before = 0;
  shard_counts(outcome.done_before, failed_before, outcome.total);
  while (true) {
    std::vector<const Task*> pending;
    std::unordered_map<std::size_t, const BoundaryRun*> run_of;
    for (const BoundaryRun* run : plan.pending()) {
      if (!in_shard(run->task.point)) continue;
      pending.push_back(&run->task);
      run_of.emplace(run->task.index, run);
    }
    if (pending.empty()) break;
    std::size_t recorded = 0, failed = 0, planned = 0;
    shard_counts(recorded, failed, planned);
    SchedulerOptions so;
    so.threads = options.threads;
    so.cancel = options.cancel;
    so.show_progress = options.show_progress;
    const SearchProgress progress = search_progress(spec, plan, in_shard);
    so.total_tasks = progress.budget;
    so.context = progress.context;
    so.cost_after_s = progress.cost_after_s;
    so.done_before = recorded;
    so.failed_before = failed;
    if (options.checkpoint_interval_s > 0) so.checkpoints.emplace(options.dir);
    so.checkpoint_interval_s = options.checkpoint_interval_s;
    so.run_config = [&run_of](const Task& task) {
      json config = run_of.at(task.index)->resolved;
      config["seed"] = task.seed;
      return config;
    };
    const SchedulerReport round = run_tasks(outer, pending, journal, so);
    add_report(outcome.run, round);
    ++outcome.rounds;
    if (round.cancelled || round.finished < pending.size()) break;
    plan = plan_boundary(spec, outer, read_journal(options.dir / kJournalFile).records);
  }
  std::size_t recorded = 0, failed = 0;
  shard_counts(recorded, failed, outcome.total);
  outcome.failed_total = failed;
  outcome.complete = !outcome.run.cancelled;
  for (std::size_t p = 0; p < plan.points.size(); ++p)
    if (in_shard(p) && !plan.points[p].done()) outcome.complete = false;
}

}  // namespace

std::vector<fs::path> write_sweep_outputs(const SweepSpec& spec, const TaskSet& tasks, const fs::path& dir,
                                          CostLedger* particle_steps) {
  // Re-read the journal so an uninterrupted run and a resumed one aggregate the same bytes.
  if (spec.boundary) {
    const BoundaryPlan plan = plan_boundary(spec, tasks, journal_records(dir));
    const std::vector<LawFit> law = fit_boundary_law(spec, tasks, plan);
    if (particle_steps)
      for (const PointSearch& point : plan.points)
        for (const BoundaryRun& run : point.runs)
          if (run.record.contains("result") && run.record["result"].is_object())
            particle_steps->add(ledger_of(run.record["result"]));
    return write_boundary_outputs(dir, BoundaryData{spec, tasks, plan, law});
  }
  const std::vector<json> records = records_by_task(tasks, journal_records(dir));
  const Aggregate agg = aggregate(spec, tasks, records);
  if (particle_steps) *particle_steps = agg.particle_steps;
  return write_outputs(dir, SweepData{spec, tasks, records, agg});
}

namespace {

// A shard's folder keeps its shard: resuming it as another shard (or as the whole sweep)
// would mix two task lists in one journal and make `status` wrong.
void check_shard(const fs::path& dir, const SweepOptions& options) {
  std::error_code ec;
  if (options.restart || !fs::exists(dir / kJournalFile, ec)) return;
  const std::optional<ShardId> held = journal_shard(read_journal(dir / kJournalFile));
  if (!held) return;  // a whole sweep, or a shard folder from before shards were recorded
  if (held->index != options.shard_index || held->count != options.shard_count)
    throw InputError("--shard", dir.string() + " holds shard " + std::to_string(held->index + 1) + "/" +
                                    std::to_string(held->count) + "; run it with --shard " +
                                    std::to_string(held->index + 1) + "/" + std::to_string(held->count));
}

}  // namespace

SweepOutcome run_sweep(const SweepSpec& spec, const TaskSet& tasks, const SweepOptions& options) {
  check_directory(spec, options.dir, options.restart, options.resume, /*restart_available=*/true);
  check_shard(options.dir, options);
  config::prepare_output_directory("--out", options.dir);
  const DirectoryLock lock(options.dir);
  HeldSweep held;
  if (options.restart) {
    remove_owned_files(options.dir);
  } else {
    held = check_directory(spec, options.dir, false, options.resume, true);  // as it is now, locked
    check_shard(options.dir, options);
  }
  claim_folder(spec, options.dir, held);

  const bool sharded = options.shard_count > 1;
  json header_fields = json::object();
  if (sharded) header_fields["shard"] = {{"index", options.shard_index + 1}, {"count", options.shard_count}};
  SweepOutcome outcome;
  // A boundary search's journal from before its header named the identity names the spec's hash.
  Journal journal(options.dir / kJournalFile, spec.identity, header_fields, {spec.hash});
  outcome.discarded = journal.discarded();
  if (options.on_started) options.on_started();
  if (spec.boundary) {
    run_rounds(spec, tasks, options, journal, outcome);
    if (!outcome.complete || options.shard_count > 1) return outcome;
    const auto t0 = std::chrono::steady_clock::now();
    outcome.outputs = write_sweep_outputs(spec, tasks, options.dir, &outcome.particle_steps);
    outcome.output_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return outcome;
  }
  const std::vector<json> done = records_by_task(tasks, journal.records(), &outcome.foreign);
  std::vector<const Task*> pending;
  std::size_t failed_before = 0;
  const std::vector<std::size_t> shard_of =
      task_shards(tasks, sharded ? options.shard_count : 1);
  for (const Task& t : tasks.tasks) {
    if (shard_of[t.index] != options.shard_index) continue;
    ++outcome.total;
    if (done[t.index].is_null())
      pending.push_back(&t);
    else
      failed_before += is_failure(record_status(done[t.index])) ? 1 : 0;  // recorded failures are results: not retried
  }
  outcome.done_before = outcome.total - pending.size();

  SchedulerOptions so;
  so.threads = options.threads;
  so.cancel = options.cancel;
  so.show_progress = options.show_progress;
  so.total_tasks = outcome.total;
  so.done_before = outcome.done_before;
  so.failed_before = failed_before;
  if (options.checkpoint_interval_s > 0) so.checkpoints.emplace(options.dir);
  so.checkpoint_interval_s = options.checkpoint_interval_s;
  if (!pending.empty()) outcome.run = run_tasks(tasks, pending, journal, so);
  outcome.failed_total = failed_before + outcome.run.failed;
  outcome.complete = outcome.done_before + outcome.run.finished == outcome.total;
  if (!outcome.complete || sharded) return outcome;

  const auto t0 = std::chrono::steady_clock::now();
  outcome.outputs = write_sweep_outputs(spec, tasks, options.dir, &outcome.particle_steps);
  outcome.output_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return outcome;
}

}  // namespace clogmap::sweep
