// `clogmap sweep` (run, resume, validate, shard a sweep), `clogmap status DIR` and
// `clogmap merge --out DIR SHARD...`.
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/plot_script.hpp"
#include "cli/slurm.hpp"
#include "cli/startup.hpp"
#include "config/output_paths.hpp"
#include "config/plausibility.hpp"
#include "sweep/boundary.hpp"
#include "sweep/cluster.hpp"
#include "sweep/cost.hpp"
#include "sweep/driver.hpp"
#include "sweep/merge.hpp"
#include "sweep/status_text.hpp"

namespace clogmap::cli {
namespace {

namespace fs = std::filesystem;

// Signal handlers may only touch lock-free atomics; the farm polls this one.
std::atomic<bool> g_cancel{false};
volatile sig_atomic_t g_signal = 0;
volatile sig_atomic_t g_checkpoints = 0;  // whether runs in flight checkpoint when stopped
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_cancel.store(true);
  static const char kAbandoned[] = "\nclogmap sweep: stopping; runs in flight are abandoned (signal again to kill now)\n";
  static const char kCheckpointed[] =
      "\nclogmap sweep: stopping; runs in flight save a checkpoint to go on from next time (signal again to kill "
      "now: they lose the time since their last one)\n";
  const bool saved = g_checkpoints != 0;
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, saved ? kCheckpointed : kAbandoned,
                                             saved ? sizeof kCheckpointed - 1 : sizeof kAbandoned - 1);
}

// Installs SIGINT/SIGTERM handlers for its lifetime.
class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    // SA_RESTART: a journal write in progress completes. SA_RESETHAND: a second signal kills
    // at once, which the journal survives as it survives kill -9.
    action.sa_flags = SA_RESTART | SA_RESETHAND;
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// "K/N" with 1 <= K <= N: plain decimal digits only (sscanf's %lu would take "-2" as 2^64 - 2).
bool parse_shard(const std::string& text, std::size_t& index, std::size_t& count) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  const std::string k = text.substr(0, slash), n = text.substr(slash + 1);
  const auto digits = [](const std::string& t) {
    return !t.empty() && t.size() <= 9 && t.find_first_not_of("0123456789") == std::string::npos;
  };
  if (!digits(k) || !digits(n)) return false;
  const std::size_t kv = std::stoul(k), nv = std::stoul(n);
  if (kv < 1 || kv > nv) return false;
  index = kv - 1;
  count = nv;
  return true;
}

// The shard a sweep folder holds: the one its journal header records, else the one its name
// says (results/<name>/shard-K-of-N, as shards were kept before the header recorded them).
std::optional<std::string> shard_of_folder(const fs::path& dir) {
  if (const auto held = sweep::journal_shard(sweep::read_journal(dir / sweep::kJournalFile)))
    return std::to_string(held->index + 1) + "/" + std::to_string(held->count);
  const std::string name = dir.filename().string();
  const std::size_t of = name.find("-of-");
  if (name.rfind("shard-", 0) != 0 || of == std::string::npos) return std::nullopt;
  const std::string shard = name.substr(6, of - 6) + "/" + name.substr(of + 4);
  std::size_t k = 0, n = 0;
  return parse_shard(shard, k, n) ? std::optional<std::string>(shard) : std::nullopt;
}

std::string output_names(const std::vector<fs::path>& paths) {
  std::string names;
  for (const fs::path& p : paths) names += (names.empty() ? "" : ", ") + p.filename().string();
  return names;
}

struct SweepArgs {
  std::string spec_path;
  std::string out;
  std::string shard;  // "K/N"
  std::optional<int> threads;
  double checkpoint_every_min = 10.0;
  bool resume = false, restart = false, validate = false, quiet = false, no_plots = false, yes = false;
};

// The plausibility warnings of every distinct config the sweep runs (each grid point, and for a
// boundary search both ends of its range there), one line per kind of warning: the first value
// that warned and how many other values of the sweep warn the same way, not one line per point.
std::vector<config::PlausibilityWarning> sweep_warnings(const sweep::SweepSpec& spec, const sweep::TaskSet& tasks) {
  std::vector<std::string> order;
  std::map<std::string, std::pair<std::string, std::set<std::string>>> by_key;  // first message, all messages
  const auto add = [&](const config::json& resolved) {
    for (const config::PlausibilityWarning& w : config::plausibility_warnings(config::to_run_config(resolved))) {
      auto [it, inserted] = by_key.try_emplace(w.key, w.message, std::set<std::string>{});
      if (inserted) order.push_back(w.key);
      it->second.second.insert(w.message);
    }
  };
  for (std::size_t p = 0; p < tasks.points.size(); ++p) {
    add(tasks.points[p].resolved);
    if (spec.boundary)
      for (const double end : {spec.boundary->settings.range_lo, spec.boundary->settings.range_hi})
        add(sweep::boundary_run_config(spec, tasks, p, end));
  }
  std::vector<config::PlausibilityWarning> out;
  for (const std::string& key : order) {
    const auto& [first, all] = by_key[key];
    std::string message = first;
    if (all.size() > 1) message += " (and " + std::to_string(all.size() - 1) + " other value(s) of " + key + " in this sweep)";
    out.push_back({key, message});
  }
  return out;
}

// "expected cost ..., about ... wall on N threads (cost model ...)": what the sweep (its shard)
// has left to run, `s`, by the cost model. A boundary search's cost is its budget's worst case.
std::string sweep_cost_line(const sweep::SweepSpec& spec, const sweep::ShardProgress& s, const std::string& shard,
                            int threads) {
  const bool resumed = s.pending_cost_s < s.cost_s;
  const double wall_s = std::max(s.pending_cost_s / threads, s.longest_pending_s);
  std::string line = "expected cost " + std::string(shard.empty() ? "" : "of shard " + shard + " ");
  if (spec.boundary) {
    const int budget = spec.boundary->settings.max_runs;
    const double per_run_s = s.runs_pending > 0 ? s.pending_cost_s / static_cast<double>(s.runs_pending) : 0.0;
    line += "at most " + sweep::core_hours_text(s.pending_cost_s) + (resumed ? " left" : "") +
            ", the budget's worst case: every point " + (resumed ? "not yet stopped spends the rest of" : "spends") +
            " max_runs_per_point = " + std::to_string(budget) + " runs (" +
            (resumed ? std::to_string(s.tasks - s.done) + " of " : "") + std::to_string(s.tasks) + " point(s), " +
            std::to_string(s.runs_pending) + " runs of about " + sweep::wall_time_text(per_run_s) +
            " of one core each" + (resumed ? "; " + sweep::core_hours_text(s.cost_s) + " for the whole budget" : "") +
            ")";
  } else {
    line += sweep::core_hours_text(s.pending_cost_s) +
            (resumed ? " left (" + std::to_string(s.tasks - s.done) + " of " + std::to_string(s.tasks) +
                           " runs not yet in the journal; " + sweep::core_hours_text(s.cost_s) + " in all)"
                     : " (" + std::to_string(s.tasks) + " runs)");
  }
  return line + ", about " + sweep::wall_time_text(wall_s) + " wall on " + std::to_string(threads) +
         (threads == 1 ? " thread" : " threads") + " (" + kCostModelRef + ")";
}

// The checks of the arguments that need no spec; a sweep folder's own spec.json
// (`clogmap sweep DIR/spec.json`) names that folder as --out, and a shard's folder its shard.
void check_sweep_args(SweepArgs& args) {
  if (args.threads && *args.threads < 1)
    throw config::InputError("--threads", "must be >= 1 (leave it out for OMP_NUM_THREADS, SLURM_CPUS_PER_TASK or "
                                          "all cores), got " + std::to_string(*args.threads));
  if (!(args.checkpoint_every_min >= 0) || args.checkpoint_every_min > 1e6)
    throw config::InputError("--checkpoint-every-min", "must be >= 0 (minutes of wall time; 0: no checkpoints)");
  std::error_code ec;
  if (!args.spec_path.empty() && fs::exists(fs::path(args.spec_path) / sweep::kSpecFile, ec))
    throw config::InputError("spec", args.spec_path + " is a sweep folder; continue it with: clogmap sweep " +
                                         shell_quote(sweep::spec_file_of(args.spec_path)));
  if (args.spec_path.empty() && args.resume && !args.out.empty() && !fs::exists(sweep::spec_file_of(args.out), ec))
    throw config::InputError("--out", "no sweep to resume in " + args.out + " (no " + sweep::kSpecFile + ")");
  if (args.spec_path.empty() || !args.out.empty()) return;
  const fs::path folder = sweep::sweep_folder_of(args.spec_path);
  if (folder.empty()) return;
  if (const auto shards = sweep::shard_count_in(folder); shards && *shards > 1)
    throw config::InputError("spec", folder.string() + " is split into " + std::to_string(*shards) +
                                         " shards: run one with --out " + shell_quote((folder / "shard-K-of-N").string()) +
                                         " --shard K/N, or see clogmap status " + shell_quote(folder.string()));
  args.out = folder.string();
  if (args.shard.empty()) args.shard = shard_of_folder(folder).value_or("");
}

// What the command sweeps: the spec and its tasks, the shard, the output folder.
struct SweepPlan {
  sweep::SweepSpec spec;
  sweep::TaskSet tasks;
  std::size_t shard_index = 0, shard_count = 1;
  fs::path dir;
  std::string shape;  // what the sweep is, for the messages: a grid's task count, or a boundary search's size
};

SweepPlan plan_sweep(const SweepArgs& args) {
  SweepPlan plan;
  plan.spec = !args.spec_path.empty()            ? sweep::load_spec(args.spec_path)
              : args.resume && !args.out.empty() ? sweep::load_spec(sweep::spec_file_of(args.out))
                                                 : sweep::parse_spec(sweep::default_spec_json());
  const sweep::SweepSpec& spec = plan.spec;
  plan.tasks = sweep::expand_tasks(spec);
  if (spec.boundary) sweep::check_boundary_range(spec, plan.tasks);
  if (!args.shard.empty() && !parse_shard(args.shard, plan.shard_index, plan.shard_count))
    throw config::InputError("--shard", "expected K/N with 1 <= K <= N, got \"" + args.shard + "\"");
  if (plan.shard_count > 1 && spec.boundary && spec.boundary->strategy == sweep::BoundaryStrategy::joint)
    throw config::InputError("--shard", "boundary.strategy joint plans each round from every outer point's runs, "
                                        "which no shard's journal holds; run it unsharded");
  plan.dir = !args.out.empty() ? fs::path(args.out)
             : plan.shard_count > 1
                 ? fs::path("results") / spec.name /
                       ("shard-" + std::to_string(plan.shard_index + 1) + "-of-" + std::to_string(plan.shard_count))
                 : fs::path("results") / spec.name;
  plan.shape = std::to_string(plan.tasks.tasks.size()) + " tasks (" + std::to_string(plan.tasks.points.size()) +
               " grid points x " + std::to_string(spec.repetitions) + " repetitions)";
  if (spec.boundary)
    plan.shape = "boundary search over " + spec.boundary->axis + " at " + std::to_string(plan.tasks.points.size()) +
                 " grid point(s), rounds of " + std::to_string(spec.boundary->settings.batch) + " up to " +
                 std::to_string(spec.boundary->settings.max_runs) + " runs each";
  return plan;
}

// --validate: the warnings, the cost and whether it needs --yes, then one line saying the spec is valid.
int validate_report(const SweepArgs& args, const SweepPlan& plan, const std::vector<config::PlausibilityWarning>& warnings,
                    const sweep::ShardProgress& left, const std::string& cost_line, const std::string& extending) {
  const sweep::SweepSpec& spec = plan.spec;
  print_warnings("sweep", warnings);
  const std::string reason = sweep::confirmation_reason(left.pending_cost_s, left.longest_pending_run_s);
  std::fprintf(stderr, "clogmap sweep: %s; %s\n", cost_line.c_str(),
               reason.empty() ? "starts without --yes"
               : args.yes     ? ("over the limits (" + reason + "), --yes given").c_str()
                              : ("it needs --yes to start: " + reason).c_str());
  const std::string size = spec.boundary ? plan.shape
                                         : std::to_string(plan.tasks.points.size()) + " grid points x " +
                                               std::to_string(spec.repetitions) + " repetitions = " +
                                               std::to_string(plan.tasks.tasks.size()) + " tasks";
  std::printf("%s: valid sweep '%s' (spec %s): %s%s\n", args.spec_path.empty() ? "built-in spec" : args.spec_path.c_str(),
              spec.name.c_str(), spec.hash.c_str(), size.c_str(), extending.c_str());
  return 0;
}

sweep::SweepOptions sweep_options(const SweepArgs& args, const SweepPlan& plan, int threads) {
  sweep::SweepOptions options;
  options.dir = plan.dir;
  options.shard_index = plan.shard_index;
  options.shard_count = plan.shard_count;
  options.threads = threads;
  options.restart = args.restart;
  options.resume = args.resume;
  options.show_progress = !args.quiet;
  options.cancel = &g_cancel;
  options.checkpoint_interval_s = 60.0 * args.checkpoint_every_min;
  return options;
}

// The run with SIGINT/SIGTERM turned into a stop of the farm.
sweep::SweepOutcome run_with_signals(const SweepPlan& plan, const sweep::SweepOptions& options) {
  g_cancel = false;
  g_signal = 0;
  g_checkpoints = options.checkpoint_interval_s > 0 ? 1 : 0;
  const SignalGuard guard;
  return sweep::run_sweep(plan.spec, plan.tasks, options);
}

// A stopped sweep: how far it got, its checkpoints, and the command that resumes it.
int report_interrupted(const sweep::SweepOutcome& outcome, const sweep::SweepOptions& options,
                       const std::string& resume_command) {
  const std::size_t done = outcome.done_before + outcome.run.finished;
  const int sig = g_signal != 0 ? g_signal : SIGINT;
  std::fprintf(stderr, "clogmap sweep: interrupted by %s: %zu/%zu tasks done and journalled in %s\n",
               sig == SIGTERM ? "SIGTERM" : "SIGINT", done, outcome.total, options.dir.c_str());
  if (const std::size_t saved = sweep::checkpoint_headers(options.dir).size(); saved > 0)
    std::fprintf(stderr, "clogmap sweep: %zu run(s) in flight checkpointed in %s: resuming goes on from them\n", saved,
                 (options.dir / sweep::kCheckpointFolder).c_str());
  std::fprintf(stderr, "resume with: %s\n", resume_command.c_str());
  return 128 + sig;
}

// A finished sweep (or shard): the counts, the time, the cost ledger, where the results are.
int report_finished(const sweep::SweepOutcome& outcome, const SweepArgs& args, const sweep::SweepOptions& options) {
  const std::size_t done = outcome.done_before + outcome.run.finished;
  std::fprintf(stderr, "clogmap sweep: %zu/%zu tasks done (%zu ran now, %zu already in the journal)", done,
               outcome.total, outcome.run.finished, outcome.done_before);
  if (outcome.failed_total > 0)
    std::fprintf(stderr, "; %zu failed (recorded as results, not retried; --restart reruns everything)",
                 outcome.failed_total);
  std::fprintf(stderr, "\n");
  if (outcome.run.elapsed_s > 0) {
    // Journal time is summed over threads; per-thread wall share is that / threads.
    const double overhead = outcome.run.journal_s / options.threads + outcome.output_s;
    std::fprintf(stderr, "clogmap sweep: %.1f s wall; journal + outputs %.3f s (%.2f%%)\n",
                 outcome.run.elapsed_s + outcome.output_s, overhead,
                 100.0 * overhead / (outcome.run.elapsed_s + outcome.output_s));
  }
  if (!outcome.outputs.empty()) {
    const sweep::CostLedger& c = outcome.particle_steps;
    const double sum = c.total() > 0 ? c.total() : 1.0;
    std::fprintf(stderr,
                 "clogmap sweep: particle-steps %.4g: fill %.4g (%.0f%%), discharge %.4g (%.0f%%), tail after the last "
                 "exit %.4g (%.0f%%)\n",
                 c.total(), c.fill, 100 * c.fill / sum, c.discharge, 100 * c.discharge / sum, c.tail,
                 100 * c.tail / sum);
  }
  if (options.shard_count > 1)
    std::printf("shard %s done in %s; join the shards with: %s merge --out DIR SHARD_DIR...\n", args.shard.c_str(),
                options.dir.c_str(), shell_quote(binary_path()).c_str());
  else
    std::printf("results in %s: %s\n", options.dir.c_str(), output_names(outcome.outputs).c_str());
  if (options.shard_count == 1 && !args.no_plots) plot_after_sweep(options.dir.string());
  return 0;
}

int sweep_main(SweepArgs args) {
  check_sweep_args(args);
  const SweepPlan plan = plan_sweep(args);
  const sweep::SweepSpec& spec = plan.spec;
  // The folder too, when --validate names one: would this command run, resume or be refused there?
  const bool folder_checked = !args.validate || !args.out.empty() || args.resume || args.restart;
  const sweep::HeldSweep held = folder_checked ? sweep::check_directory(spec, plan.dir, args.restart, args.resume,
                                                                        /*restart_available=*/true)
                                               : sweep::HeldSweep{};
  // An extended search says so where it starts (and --validate where it would).
  const std::string extending = held.extension.empty() ? "" : "; extending: " + held.extension;
  // The warnings come once the command is known to go ahead: a refusal stays one line.
  const std::vector<config::PlausibilityWarning> warnings = sweep_warnings(spec, plan.tasks);
  // What this command would run: its shard's tasks that DIR's journal does not hold yet (all of
  // them after --restart), as `clogmap slurm` counts what is left.
  std::vector<config::json> records;
  if (folder_checked && !args.restart) records = sweep::read_journal(plan.dir / sweep::kJournalFile).records;
  const sweep::ShardProgress left =
      sweep::progress_of_records(spec, plan.tasks, std::move(records), plan.shard_count).shards[plan.shard_index];
  const int threads = args.threads ? *args.threads : sweep::default_threads();
  const std::string cost_line = sweep_cost_line(spec, left, plan.shard_count > 1 ? args.shard : "", threads);
  if (args.validate) return validate_report(args, plan, warnings, left, cost_line, extending);

  sweep::SweepOptions options = sweep_options(args, plan, threads);
  // The folder's own spec.json resumes it from any working directory.
  std::string resume_command = shell_quote(binary_path()) + " sweep " +
                               shell_quote((fs::absolute(options.dir).lexically_normal() / sweep::kSpecFile).string());
  if (args.threads) resume_command += " --threads " + std::to_string(*args.threads);
  if (plan.shard_count > 1) resume_command += " --shard " + args.shard;

  // The folder is checked (above) and created before the first line of progress, and the cost
  // gate comes before it is created: a refusal is one line and writes nothing.
  require_confirmation(left.pending_cost_s, left.longest_pending_run_s, args.yes);
  config::prepare_output_directory("--out", options.dir);
  options.on_started = [&] {
    print_warnings("sweep", warnings);
    std::fprintf(stderr, "clogmap sweep: %s\n", cost_line.c_str());
    std::fprintf(stderr, "clogmap sweep: '%s', %s%s into %s on %d thread(s)%s\n", spec.name.c_str(), plan.shape.c_str(),
                 plan.shard_count > 1 ? (", shard " + args.shard).c_str() : "", options.dir.c_str(), options.threads,
                 extending.c_str());
  };

  const sweep::SweepOutcome outcome = run_with_signals(plan, options);
  if (outcome.foreign > 0)
    std::fprintf(stderr,
                 "clogmap sweep: ignored %zu journal record(s) of tasks not in this sweep (made under another "
                 "model version or other run-config defaults, or in a last round a smaller budget cut short); their "
                 "points run again\n",
                 outcome.foreign);
  if (outcome.discarded > 0)
    std::fprintf(stderr, "clogmap sweep: discarded %zu damaged journal line(s); those tasks run again\n",
                 outcome.discarded);
  if (g_signal != 0 || !outcome.complete) return report_interrupted(outcome, options, resume_command);
  return report_finished(outcome, args, options);
}

int merge_main(const std::string& out, const std::vector<std::string>& inputs) {
  std::vector<fs::path> dirs(inputs.begin(), inputs.end());
  (void)sweep::merge_sweeps(out, dirs);
  const sweep::SweepSpec spec = sweep::load_spec(sweep::spec_file_of(out));
  const sweep::Completion done = sweep::sweep_completion(spec, sweep::expand_tasks(spec), out);
  std::fprintf(stderr, "clogmap merge: %zu/%zu tasks recorded in %s\n", done.recorded, done.total, out.c_str());
  if (!done.complete) {
    std::fprintf(stderr, "clogmap merge: incomplete: merge the missing shards too, or run them here with: %s sweep %s\n",
                 shell_quote(binary_path()).c_str(),
                 shell_quote((fs::absolute(out).lexically_normal() / sweep::kSpecFile).string()).c_str());
    return 1;
  }
  std::printf("results in %s: %s\n", out.c_str(),
              spec.boundary ? "results.h5, boundary.csv" : "results.h5, phase_diagram.csv, phase_diagram.svg");
  plot_after_sweep(out);
  return 0;
}

int status_main(const std::string& dir, bool runs) {
  std::error_code ec;
  std::string spec_path = sweep::spec_file_of(dir);
  if (!fs::exists(spec_path, ec)) {
    // Shards run by hand into DIR/shard-K-of-N/ leave DIR without a spec of its own: theirs is it.
    if (const std::optional<std::size_t> n = sweep::shard_count_in(dir))
      for (std::size_t k = 1; k <= *n && !fs::exists(spec_path, ec); ++k)
        spec_path = sweep::spec_file_of((fs::path(dir) / sweep::shard_folder_name(k, *n)).string());
    if (!fs::exists(spec_path, ec))
      throw config::InputError(dir, std::string("not a sweep folder (no ") + sweep::kSpecFile +
                                        ", and no shard-K-of-N folder holding one)");
  }
  const sweep::SweepSpec spec = sweep::load_spec(spec_path);
  const sweep::TaskSet tasks = sweep::expand_tasks(spec);
  sweep::JournalScan journal = sweep::read_journal(fs::path(dir) / sweep::kJournalFile);
  const std::optional<std::size_t> shards = sweep::shard_count_in(dir);
  if (!shards) {
    std::fputs((runs ? sweep::runs_text(spec, tasks, journal.records) : sweep::status_text(spec, tasks, journal)).c_str(),
               stdout);
    if (!runs) std::fputs(sweep::checkpoints_text(spec, tasks, journal.records, dir).c_str(), stdout);
    return 0;
  }
  // A folder split into shards: the grid table over every journal in it, then the shards.
  const sweep::ClusterProgress progress = sweep::cluster_progress(spec, tasks, dir, *shards);
  journal.records = progress.found;
  if (runs) {
    std::fputs(sweep::runs_text(spec, tasks, journal.records).c_str(), stdout);
    return 0;
  }
  std::fputs(sweep::status_text(spec, tasks, journal).c_str(), stdout);
  std::fputs(cluster_status_text(spec, tasks, dir, *shards).c_str(), stdout);
  for (std::size_t k = 1; k <= *shards; ++k)
    std::fputs(sweep::checkpoints_text(spec, tasks, journal.records, fs::path(dir) / sweep::shard_folder_name(k, *shards))
                   .c_str(),
               stdout);
  return 0;
}


}  // namespace

void add_sweep_commands(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a phase-diagram sweep (resumable): tasks = grid points x repetitions, one engine run each");
  sweep->add_option("spec", args->spec_path,
                    "Sweep spec JSON (schemas/sweep.schema.json); default: the built-in spec. A sweep folder's own "
                    "DIR/spec.json resumes DIR");
  sweep->add_option("--out", args->out, "Output folder (default results/<name>/)");
  CLI::Option* threads = sweep->add_option(
      "--threads", args->threads, "Worker threads, >= 1 (default OMP_NUM_THREADS, SLURM_CPUS_PER_TASK, all cores)");
  CLI::Option* resume = sweep->add_flag("--resume", args->resume,
                                        "Continue the sweep in --out (its spec.json when no SPEC is given); "
                                        "rerunning the same command resumes too. Recorded tasks are skipped, "
                                        "failed (unstable) ones included: they are results");
  sweep->add_flag("--restart", args->restart, "Discard the results in the output folder, even of another spec")
      ->excludes(resume);
  CLI::Option* quiet = sweep->add_flag("--quiet", args->quiet, "No progress line");
  CLI::Option* checkpoint_every = sweep->add_option(
      "--checkpoint-every-min", args->checkpoint_every_min,
      "Minutes of wall time between checkpoints of each run in flight (DIR/checkpoints/); a stopped sweep "
      "(SIGINT, SIGTERM) also checkpoints them, and a resumed one goes on from there, with the same bits. "
      "0: no checkpoints (default 10)");
  sweep
      ->add_flag("--validate", args->validate,
                 "Only check the spec (and the --out folder, when given) and print the task count")
      ->excludes(threads)
      ->excludes(quiet)
      ->excludes(checkpoint_every);
  sweep->add_flag("--yes", args->yes,
                  "Start even if the expected cost is above a core-week (168 core-hours) in all or one run above a "
                  "day of one core (the cost line says; without --yes such a sweep is refused, and --validate says "
                  "whether it would be)");
  sweep->add_flag("--no-plots", args->no_plots, "Do not draw the figures into DIR/plots/ at the end (clogmap plot)");
  sweep->add_option(
      "--shard", args->shard,
      "Run only shard K of N (tasks balanced by expected cost, the same split on every machine; default "
      "folder results/<name>/shard-K-of-N); join with `clogmap merge`");
  sweep->callback([args, &exit_status] { exit_status = guarded("sweep", [&] { return sweep_main(*args); }); });

  auto dir = std::make_shared<std::string>();
  auto runs = std::make_shared<bool>(false);
  CLI::App* status = app.add_subcommand(
      "status", "Done / pending / failed tasks per grid point of a sweep folder; per shard (and its SLURM jobs) "
                "for a folder split by `clogmap slurm`");
  status->add_option("dir", *dir, "Sweep output folder")->required();
  status->add_flag("--runs", *runs,
                   "One line per recorded run instead (axis values, status, disks out, wall time, particle-steps "
                   "of fill / discharge / tail), from every journal in DIR");
  status->callback(
      [dir, runs, &exit_status] { exit_status = guarded("status", [&] { return status_main(*dir, *runs); }); });

  auto merge_out = std::make_shared<std::string>();
  auto merge_in = std::make_shared<std::vector<std::string>>();
  CLI::App* merge = app.add_subcommand(
      "merge", "Join the journals of sweep shards (same spec) into one folder and write its outputs");
  merge->add_option("--out", *merge_out, "Folder of the merged sweep (created, or extended if it holds the same spec)")
      ->required();
  merge->add_option("shards", *merge_in, "Shard folders")->required();
  merge->callback([merge_out, merge_in, &exit_status] {
    exit_status = guarded("merge", [&] { return merge_main(*merge_out, *merge_in); });
  });
}

}  // namespace clogmap::cli
