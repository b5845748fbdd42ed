#include "sweep/driver.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "config/output_paths.hpp"
#include "config/run_config_json.hpp"
#include "sweep/aggregate.hpp"
#include "sweep/boundary.hpp"
#include "sweep/checkpoint.hpp"
#include "sweep/hash.hpp"
#include "sweep/output.hpp"
#include "sweep/task_status.hpp"

namespace clogmap::sweep {
namespace {

namespace fs = std::filesystem;
using config::InputError;

// Everything a sweep writes into DIR (and its checkpoints/ folder); --restart removes exactly
// these, nothing else.
const char* const kOwnedFiles[] = {kSpecFile,           kJournalFile,        "results.h5",
                                   "phase_diagram.csv", "phase_diagram.svg", "boundary.csv"};


// Exclusive flock on DIR itself for the lifetime of a sweep: two sweeps appending to one
// journal would each skip nothing the other is running. The kernel drops it when the process
// dies, so kill -9 leaves no stale lock.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) throw std::runtime_error("cannot open " + dir.string());
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw std::runtime_error("another clogmap sweep or merge is using " + dir.string());
    }
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_;
};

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

std::vector<json> all_records(const fs::path& dir) { return read_journal(dir / kJournalFile).records; }

}  // namespace

void write_spec_file(const SweepSpec& spec, const fs::path& dir) {
  json saved = spec.canonical;
  saved["spec_hash"] = spec.hash;
  write_file_atomic(dir / kSpecFile, saved.dump(2) + "\n");
}

std::optional<ShardId> journal_shard(const JournalScan& journal) {
  if (!journal.header.is_object() || !journal.header.contains("shard")) return std::nullopt;
  const json& shard = journal.header["shard"];
  if (!shard.is_object() || !shard.value("index", json()).is_number_integer() ||
      !shard.value("count", json()).is_number_integer())
    return std::nullopt;
  const long long k = shard["index"].get<long long>(), n = shard["count"].get<long long>();
  if (k < 1 || k > n) return std::nullopt;
  return ShardId{static_cast<std::size_t>(k - 1), static_cast<std::size_t>(n)};
}

HeldSweep check_directory(const SweepSpec& spec, const fs::path& dir, bool restart, bool resume,
                          bool restart_available) {
  const std::string discard = restart_available ? "use --restart to discard it" : "remove it or give another --out";
  const std::string elsewhere =
      restart_available ? "use --restart to discard its results, or another --out" : "give another --out";
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    if (resume) throw InputError("--out", "no sweep to resume in " + dir.string());
    return {};
  }
  if (!fs::is_directory(dir, ec)) throw InputError("--out", dir.string() + " exists and is not a directory");
  if (restart) return {};
  const fs::path spec_path = dir / kSpecFile;
  if (!fs::exists(spec_path, ec)) {
    if (fs::exists(dir / kJournalFile, ec))
      throw InputError("--out", dir.string() + " has a journal but no spec.json; " + discard);
    if (resume) throw InputError("--out", "no sweep to resume in " + dir.string());
    return {};
  }
  SweepSpec existing;
  try {
    existing = load_spec(spec_path.string());
  } catch (const InputError& e) {
    throw InputError("--out", spec_path.string() + " is not a valid spec (" + e.what() + "); " + discard);
  }
  if (existing.identity != spec.identity)
    throw InputError("--out", dir.string() + " holds a different sweep (spec hash " + existing.hash + ", this spec " +
                                  spec.hash + "); " + elsewhere);
  HeldSweep held{existing.hash, ""};
  if (existing.hash == spec.hash) return held;
  // The same search with other stop settings. Only a later stop replays the folder's rounds as
  // they ran: an earlier one would leave points that already ran past it.
  const SearchSettings& was = existing.boundary->settings;
  const SearchSettings& now = spec.boundary->settings;
  if (now.max_runs < was.max_runs)
    throw InputError("boundary.max_runs_per_point",
                     dir.string() + " holds a search of up to " + std::to_string(was.max_runs) +
                         " runs per point and this spec has " + std::to_string(now.max_runs) +
                         ": a search can be extended to a larger budget, never cut back; " + elsewhere);
  if (now.relative_precision > was.relative_precision)
    throw InputError("boundary.relative_precision",
                     dir.string() + " holds a search to relative_precision " +
                         value_text(json(was.relative_precision)) + " and this spec has " +
                         value_text(json(now.relative_precision)) +
                         ": a search can be extended to a tighter precision, never loosened; " + elsewhere);
  const auto change = [&](const char* key, const std::string& from, const std::string& to) {
    if (from == to) return;
    held.extension += (held.extension.empty() ? "" : ", ") + std::string(key) + " " + from + " -> " + to;
  };
  change("max_runs_per_point", std::to_string(was.max_runs), std::to_string(now.max_runs));
  change("relative_precision", value_text(json(was.relative_precision)), value_text(json(now.relative_precision)));
  return held;
}

void claim_folder(const SweepSpec& spec, const fs::path& dir, const HeldSweep& held) {
  std::error_code ec;
  if (held.extension.empty()) {
    if (!fs::exists(dir / kSpecFile, ec)) write_spec_file(spec, dir);
    return;
  }
  // The journal first: a crash between the two leaves a header naming the identity, which
  // either spec accepts.
  const json header = read_journal(dir / kJournalFile).header;
  if (header.is_object() && header.value("spec_hash", std::string()) == held.hash)
    rename_journal_spec(dir / kJournalFile, spec.identity);
  write_spec_file(spec, dir);
}

std::string spec_file_of(const fs::path& dir) { return (dir / kSpecFile).string(); }

fs::path sweep_folder_of(const fs::path& spec_file) {
  if (spec_file.filename() != kSpecFile) return {};
  json document;
  try {
    document = config::read_json_file(spec_file.string());
  } catch (const InputError&) {
    return {};  // load_spec reports it
  }
  if (!document.is_object() || !document.contains("spec_hash")) return {};
  const fs::path folder = spec_file.parent_path();
  return folder.empty() ? fs::path(".") : folder;
}

std::vector<json> records_by_task(const TaskSet& tasks, const std::vector<json>& journal_records,
                                  std::size_t* foreign) {
  std::unordered_map<std::uint64_t, std::size_t> index_of;
  for (const Task& t : tasks.tasks) index_of.emplace(t.id, t.index);
  std::vector<json> by_task(tasks.tasks.size());
  for (const json& record : journal_records) {
    std::uint64_t id = 0;
    if (!record.contains("id") || !record["id"].is_string() || !parse_hex64(record["id"].get<std::string>(), id))
      continue;
    const auto it = index_of.find(id);
    if (it == index_of.end()) {
      if (foreign != nullptr) ++*foreign;
    } else if (by_task[it->second].is_null()) {
      by_task[it->second] = record;
    }
  }
  return by_task;
}

std::vector<fs::path> write_sweep_outputs(const SweepSpec& spec, const TaskSet& tasks, const fs::path& dir,
                                          CostLedger* particle_steps) {
  // Re-read the journal so an uninterrupted run and a resumed one aggregate the same bytes.
  if (spec.boundary) {
    const BoundaryPlan plan = plan_boundary(spec, tasks, all_records(dir));
    const std::vector<LawFit> law = fit_boundary_law(spec, tasks, plan);
    if (particle_steps)
      for (const PointSearch& point : plan.points)
        for (const BoundaryRun& run : point.runs)
          if (run.record.contains("result") && run.record["result"].is_object())
            particle_steps->add(ledger_of(run.record["result"]));
    return write_boundary_outputs(dir, BoundaryData{spec, tasks, plan, law});
  }
  const std::vector<json> records = records_by_task(tasks, all_records(dir));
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
  std::error_code ec;
  HeldSweep held;
  if (options.restart) {
    for (const char* name : kOwnedFiles) fs::remove(options.dir / name, ec);
    fs::remove_all(options.dir / kCheckpointFolder, ec);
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
    std::vector<json> pooled = all_records(out);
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
    const BoundaryPlan plan = plan_boundary(spec, tasks, all_records(dir));
    c.recorded = plan.recorded();
    c.total = c.recorded + plan.pending().size();
    c.complete = plan.complete();
    return c;
  }
  for (const json& r : records_by_task(tasks, all_records(dir))) c.recorded += r.is_null() ? 0 : 1;
  c.total = tasks.tasks.size();
  c.complete = c.recorded == c.total;
  return c;
}

namespace {

// What the recorded runs cost, summed from their own wall_time_s: a folder's journal outlives the
// calls that wrote it (a call killed mid-sweep logs no wall time of its own), so this is the
// figure a report can always quote.
std::string run_time_line(const std::vector<const json*>& records) {
  double seconds = 0;
  std::size_t timed = 0;
  for (const json* record : records)
    if (const auto w = wall_time_of(*record)) {
      seconds += *w;
      ++timed;
    }
  char text[160];
  std::snprintf(text, sizeof text, "run time: %.0f s (%.2f core-hours) summed over %zu recorded run(s)\n", seconds,
                seconds / 3600.0, timed);
  return text;
}

}  // namespace

std::string status_text(const SweepSpec& spec, const TaskSet& tasks, const JournalScan& journal) {
  const std::optional<ShardId> shard = journal_shard(journal);
  const std::vector<std::size_t> shard_of = task_shards(tasks, shard ? shard->count : 1);
  const std::size_t mine = shard ? shard->index : 0;
  if (spec.boundary) {
    std::vector<bool> in_this_shard;
    if (shard)
      for (const Task& t : tasks.tasks) in_this_shard.push_back(shard_of[t.index] == mine);
    const BoundaryPlan plan = plan_boundary(spec, tasks, journal.records);
    std::vector<const json*> recorded;
    for (const PointSearch& point : plan.points)
      for (const BoundaryRun& run : point.runs)
        if (!run.record.is_null()) recorded.push_back(&run.record);
    return boundary_status_text(spec, tasks, plan, journal.discarded, in_this_shard) + run_time_line(recorded);
  }
  std::size_t foreign = 0;
  const std::vector<json> records = records_by_task(tasks, journal.records, &foreign);
  const std::size_t points = tasks.points.size();
  std::vector<std::size_t> done(points), pending(points), failed(points), clogged(points), other(points);
  for (const Task& t : tasks.tasks) {
    const json& r = records[t.index];
    if (r.is_null()) {
      ++(shard_of[t.index] == mine ? pending : other)[t.point];
      continue;
    }
    ++done[t.point];  // a record counts wherever it came from: results are pure functions
    failed[t.point] += is_failure(record_status(r)) ? 1 : 0;
    clogged[t.point] += record_status(r) == TaskStatus::clogged ? 1 : 0;
  }
  std::string out = "sweep " + spec.name + " (spec " + spec.hash + "), " + std::to_string(points) +
                    " grid points x " + std::to_string(spec.repetitions) + " repetitions";
  if (shard)
    out += "; this folder runs shard " + std::to_string(shard->index + 1) + " of " + std::to_string(shard->count);
  out += "\n";
  for (const Axis& axis : spec.grid) out += axis.path + "\t";
  out += shard ? "done\tpending\tfailed\tclogged\tother_shards\n" : "done\tpending\tfailed\tclogged\n";
  std::size_t total_done = 0, total_pending = 0, total_failed = 0, total_other = 0;
  for (std::size_t p = 0; p < points; ++p) {
    for (std::size_t a = 0; a < spec.grid.size(); ++a)
      out += value_text(spec.grid[a].values[tasks.points[p].axis_index[a]]) + "\t";
    out += std::to_string(done[p]) + "\t" + std::to_string(pending[p]) + "\t" + std::to_string(failed[p]) + "\t" +
           std::to_string(clogged[p]);
    if (shard) {
      out += '\t';
      out += std::to_string(other[p]);
    }
    out += '\n';
    total_done += done[p];
    total_pending += pending[p];
    total_failed += failed[p];
    total_other += other[p];
  }
  out += "total: " + std::to_string(total_done) + "/" + std::to_string(tasks.tasks.size()) + " done, " +
         std::to_string(total_pending) + " pending, " + std::to_string(total_failed) + " failed";
  if (shard) out += ", " + std::to_string(total_other) + " of other shards (not run here)";
  if (foreign > 0)
    out += " (" + std::to_string(foreign) + " journal record(s) of another model version or defaults ignored)";
  if (journal.discarded > 0)
    out += " (" + std::to_string(journal.discarded) + " damaged journal line(s) will be discarded on resume)";
  out += "\n";
  std::vector<const json*> recorded;
  for (const json& r : records)
    if (!r.is_null()) recorded.push_back(&r);
  return out + run_time_line(recorded);
}

namespace {

// One row of runs_text: what a recorded run gave and what it cost, from its journal record.
std::string run_row(const json& record) {
  const json empty = json::object();
  const json& r = record.contains("result") ? record["result"] : empty;
  const auto number = [&](const char* key) {
    if (!r.contains(key) || !r[key].is_number()) return std::string("-");
    return r[key].is_number_float() ? readable_number(r[key].get<double>()) : value_text(r[key]);
  };
  std::string row = record.value("status", std::string("-"));
  for (const char* key : {"discharged", "wall_time_s", "fill_particle_steps", "discharge_particle_steps",
                          "tail_particle_steps"}) {
    row += '\t';
    row += number(key);
  }
  return row + "\n";
}

}  // namespace

std::string checkpoints_text(const SweepSpec& spec, const TaskSet& tasks, const std::vector<json>& records,
                             const fs::path& dir) {
  const std::vector<json> headers = checkpoint_headers(dir);
  if (headers.empty()) return "";
  std::map<std::string, std::string> label_of;  // by task id (hex), of the runs planned now
  const auto label = [&](const Task& task, const std::string& extra) {
    std::string text = describe_point(spec, tasks.points[task.point].axis_index);
    if (!extra.empty()) text += (text.empty() ? "" : ", ") + extra;
    label_of[hex64(task.id)] = text.empty() ? "" : text + ", ";
  };
  if (spec.boundary) {
    const BoundaryPlan plan = plan_boundary(spec, tasks, records);
    for (const BoundaryRun* run : plan.pending())
      label(run->task, spec.boundary->axis + "=" + value_text(json(run->value)));
  } else {
    std::unordered_set<std::string> wanted;
    for (const json& h : headers) wanted.insert(h.value("task", std::string()));
    for (const Task& t : tasks.tasks)
      if (wanted.count(hex64(t.id)) != 0) label(t, "");
  }
  std::string text = "checkpointed runs in flight: " + std::to_string(headers.size()) + " (in " +
                     (dir / kCheckpointFolder).string() + "; resuming goes on from them)\n";
  for (const json& h : headers) {
    const std::string phase = h.value("phase", std::string("?"));
    char limit[64] = "";
    if (phase == "discharge") std::snprintf(limit, sizeof limit, " of %.4g s", h.value("phase_time_limit_s", 0.0));
    const auto known = label_of.find(h.value("task", std::string()));
    // A checkpoint of no run planned now (another spec's task) is listed all the same: resuming
    // this spec will not use it, and a user should see what the folder holds.
    const std::string what = known != label_of.end() ? known->second : "not a run this spec plans now, ";
    char line[512];
    std::snprintf(line, sizeof line, "  task %d (%spoint %d, repetition %d): %s at %.4g s%s, %d disks in, %d out, %.3g particle-steps\n",
                  h.value("index", -1), what.c_str(), h.value("point", -1), h.value("repetition", -1), phase.c_str(),
                  h.value("phase_time_s", 0.0), limit, h.value("present", 0), h.value("discharged", 0),
                  h.value("particle_steps", 0.0));
    text += line;
  }
  return text;
}

std::string runs_text(const SweepSpec& spec, const TaskSet& tasks, const std::vector<json>& records) {
  std::string out;
  for (const Axis& axis : spec.grid) out += axis.path + "\t";
  if (spec.boundary) out += spec.boundary->axis + "\tround\t";
  out += "repetition\tstatus\tdischarged\twall_time_s\tfill_particle_steps\tdischarge_particle_steps\t"
         "tail_particle_steps\n";
  const auto coordinates = [&](std::size_t point) {
    std::string text;
    for (std::size_t a = 0; a < spec.grid.size(); ++a)
      text += value_text(spec.grid[a].values[tasks.points[point].axis_index[a]]) + "\t";
    return text;
  };
  if (spec.boundary) {
    const BoundaryPlan plan = plan_boundary(spec, tasks, records);
    for (std::size_t p = 0; p < plan.points.size(); ++p)
      for (const BoundaryRun& run : plan.points[p].runs)
        if (!run.record.is_null())
          out += coordinates(p) + readable_number(run.value, 6) + "\t" + std::to_string(run.round + 1) + "\t" +
                 std::to_string(run.task.repetition) + "\t" + run_row(run.record);
    return out;
  }
  const std::vector<json> by_task = records_by_task(tasks, records);
  for (const Task& t : tasks.tasks)
    if (!by_task[t.index].is_null())
      out += coordinates(t.point) + std::to_string(t.repetition) + "\t" + run_row(by_task[t.index]);
  return out;
}

}  // namespace clogmap::sweep
