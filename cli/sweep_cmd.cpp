// `clogmap sweep` (run, resume, validate, shard a sweep), `clogmap status DIR` and
// `clogmap merge --out DIR SHARD...`.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/plot_script.hpp"
#include "cli/slurm.hpp"
#include "sweep/boundary.hpp"
#include "sweep/cluster.hpp"
#include "sweep/driver.hpp"

namespace clogmap::cli {
namespace {

namespace fs = std::filesystem;

// Signal handlers may only touch lock-free atomics; the farm polls this one.
std::atomic<bool> g_cancel{false};
volatile sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_cancel.store(true);
  static const char kMessage[] = "\nclogmap sweep: stopping; runs in flight are abandoned (signal again to kill now)\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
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

std::string output_names(const std::vector<fs::path>& paths) {
  std::string names;
  for (const fs::path& p : paths) names += (names.empty() ? "" : ", ") + p.filename().string();
  return names;
}

struct SweepArgs {
  std::string spec_path;
  std::string out;
  std::string shard;  // "K/N"
  int threads = 0;
  bool resume = false, restart = false, validate = false, quiet = false, no_plots = false;
};

int sweep_main(const SweepArgs& args) {
  using sweep::SweepSpec;
  SweepSpec spec;
  sweep::TaskSet tasks;
  try {
    if (!args.spec_path.empty())
      spec = sweep::load_spec(args.spec_path);
    else if (args.resume && !args.out.empty())
      spec = sweep::load_spec((fs::path(args.out) / sweep::kSpecFile).string());
    else
      spec = sweep::parse_spec(sweep::default_spec_json());
    tasks = sweep::expand_tasks(spec);
    if (spec.boundary) sweep::check_boundary_range(spec, tasks);
  } catch (const config::InputError& e) {
    std::fprintf(stderr, "clogmap sweep: %s\n", e.what());
    return 2;
  }
  std::size_t shard_index = 0, shard_count = 1;
  if (!args.shard.empty()) {
    unsigned long k = 0, n = 0;
    char rest = 0;
    if (std::sscanf(args.shard.c_str(), "%lu/%lu%c", &k, &n, &rest) != 2 || k < 1 || k > n) {
      std::fprintf(stderr, "clogmap sweep: --shard: expected K/N with 1 <= K <= N, got \"%s\"\n", args.shard.c_str());
      return 2;
    }
    shard_index = k - 1;
    shard_count = n;
  }
  const std::size_t total = tasks.tasks.size();
  // What the sweep is, for the messages: a grid's task count, or a boundary search's size.
  std::string shape = std::to_string(total) + " tasks (" + std::to_string(tasks.points.size()) + " grid points x " +
                      std::to_string(spec.repetitions) + " repetitions)";
  if (spec.boundary)
    shape = "boundary search over " + spec.boundary->axis + " at " + std::to_string(tasks.points.size()) +
            " grid point(s), rounds of " + std::to_string(spec.boundary->settings.batch) + " up to " +
            std::to_string(spec.boundary->settings.max_runs) + " runs each";
  if (args.validate && spec.boundary) {
    std::printf("%s: valid sweep '%s' (spec %s): %s\n", args.spec_path.empty() ? "built-in spec" : args.spec_path.c_str(),
                spec.name.c_str(), spec.hash.c_str(), shape.c_str());
    return 0;
  }
  if (args.validate) {
    std::printf("%s: valid sweep '%s' (spec %s): %zu grid points x %d repetitions = %zu tasks\n",
                args.spec_path.empty() ? "built-in spec" : args.spec_path.c_str(), spec.name.c_str(), spec.hash.c_str(),
                tasks.points.size(), spec.repetitions, total);
    return 0;
  }

  sweep::SweepOptions options;
  options.dir = !args.out.empty() ? fs::path(args.out)
                : shard_count > 1
                    ? fs::path("results") / spec.name /
                          ("shard-" + std::to_string(shard_index + 1) + "-of-" + std::to_string(shard_count))
                    : fs::path("results") / spec.name;
  options.shard_index = shard_index;
  options.shard_count = shard_count;
  options.threads = args.threads > 0 ? args.threads : sweep::default_threads();
  options.restart = args.restart;
  options.resume = args.resume;
  options.show_progress = !args.quiet;
  options.cancel = &g_cancel;
  std::string resume_command = "clogmap sweep";
  if (!args.spec_path.empty()) resume_command += " " + shell_quote(args.spec_path);
  resume_command += " --out " + shell_quote(options.dir.string());
  if (args.threads > 0) resume_command += " --threads " + std::to_string(args.threads);
  if (shard_count > 1) resume_command += " --shard " + args.shard;

  sweep::SweepOutcome outcome;
  {
    g_cancel = false;
    g_signal = 0;
    const SignalGuard guard;
    try {
      std::fprintf(stderr, "clogmap sweep: '%s', %s%s into %s on %d thread(s)\n", spec.name.c_str(), shape.c_str(),
                   shard_count > 1 ? (", shard " + args.shard).c_str() : "", options.dir.c_str(), options.threads);
      outcome = sweep::run_sweep(spec, tasks, options);
    } catch (const config::InputError& e) {
      std::fprintf(stderr, "clogmap sweep: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "clogmap sweep: error: %s\n", e.what());
      return 1;
    }
  }
  if (outcome.foreign > 0)
    std::fprintf(stderr,
                 "clogmap sweep: ignored %zu journal record(s) of tasks not in this sweep (made under another "
                 "model version or other run-config defaults); their points run again\n",
                 outcome.foreign);
  if (outcome.discarded > 0)
    std::fprintf(stderr, "clogmap sweep: discarded %zu damaged journal line(s); those tasks run again\n",
                 outcome.discarded);
  const std::size_t done = outcome.done_before + outcome.run.finished;
  if (g_signal != 0 || !outcome.complete) {
    const int sig = g_signal != 0 ? g_signal : SIGINT;
    std::fprintf(stderr, "clogmap sweep: interrupted by %s: %zu/%zu tasks done and journalled in %s\n",
                 sig == SIGTERM ? "SIGTERM" : "SIGINT", done, outcome.total, options.dir.c_str());
    std::fprintf(stderr, "resume with: %s\n", resume_command.c_str());
    return 128 + sig;
  }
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
  if (shard_count > 1)
    std::printf("shard %s done in %s; join the shards with: clogmap merge --out DIR SHARD_DIR...\n", args.shard.c_str(),
                options.dir.c_str());
  else
    std::printf("results in %s: %s\n", options.dir.c_str(), output_names(outcome.outputs).c_str());
  if (shard_count == 1 && !args.no_plots) plot_after_sweep(options.dir.string());
  return 0;
}

int merge_main(const std::string& out, const std::vector<std::string>& inputs) {
  try {
    std::vector<fs::path> dirs(inputs.begin(), inputs.end());
    (void)sweep::merge_sweeps(out, dirs);
    const sweep::SweepSpec spec = sweep::load_spec((fs::path(out) / sweep::kSpecFile).string());
    const sweep::Completion done = sweep::sweep_completion(spec, sweep::expand_tasks(spec), out);
    std::fprintf(stderr, "clogmap merge: %zu/%zu tasks recorded in %s\n", done.recorded, done.total, out.c_str());
    if (!done.complete) {
      std::fprintf(
          stderr,
          "clogmap merge: incomplete: run the missing shards, or resume with: clogmap sweep --resume --out %s\n",
          shell_quote(out).c_str());
      return 1;
    }
    std::printf("results in %s: %s\n", out.c_str(),
                spec.boundary ? "results.h5, boundary.csv" : "results.h5, phase_diagram.csv, phase_diagram.svg");
    plot_after_sweep(out);
    return 0;
  } catch (const config::InputError& e) {
    std::fprintf(stderr, "clogmap merge: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clogmap merge: error: %s\n", e.what());
    return 1;
  }
}

int status_main(const std::string& dir) {
  try {
    const sweep::SweepSpec spec = sweep::load_spec((fs::path(dir) / sweep::kSpecFile).string());
    const sweep::TaskSet tasks = sweep::expand_tasks(spec);
    sweep::JournalScan journal = sweep::read_journal(fs::path(dir) / sweep::kJournalFile);
    const std::optional<std::size_t> shards = sweep::shard_count_in(dir);
    if (!shards) {
      std::fputs(sweep::status_text(spec, tasks, journal).c_str(), stdout);
      return 0;
    }
    // A folder split into shards: the grid table over every journal in it, then the shards.
    const sweep::ClusterProgress progress = sweep::cluster_progress(tasks, dir, *shards);
    journal.records.clear();
    for (const sweep::json& r : progress.records)
      if (!r.is_null()) journal.records.push_back(r);
    std::fputs(sweep::status_text(spec, tasks, journal).c_str(), stdout);
    std::fputs(cluster_status_text(spec, tasks, dir, *shards).c_str(), stdout);
    return 0;
  } catch (const config::InputError& e) {
    std::fprintf(stderr, "clogmap status: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clogmap status: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

void add_sweep_commands(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a phase-diagram sweep (resumable): tasks = grid points x repetitions, one engine run each");
  sweep->add_option("spec", args->spec_path, "Sweep spec JSON (schemas/sweep.schema.json); default: the built-in spec");
  sweep->add_option("--out", args->out, "Output folder (default results/<name>/)");
  sweep
      ->add_option("--threads", args->threads,
                   "Worker threads (default OMP_NUM_THREADS, SLURM_CPUS_PER_TASK, all cores)")
      ->check(CLI::PositiveNumber);
  CLI::Option* resume = sweep->add_flag("--resume", args->resume,
                                        "Continue the sweep in --out (its spec.json when no SPEC is given); "
                                        "rerunning the same command resumes too. Recorded tasks are skipped, "
                                        "failed (unstable) ones included: they are results");
  sweep->add_flag("--restart", args->restart, "Discard the results in the output folder, even of another spec")
      ->excludes(resume);
  sweep->add_flag("--validate", args->validate, "Only check the spec and print the task count");
  sweep->add_flag("--quiet", args->quiet, "No progress line");
  sweep->add_flag("--no-plots", args->no_plots, "Do not draw the figures into DIR/plots/ at the end (clogmap plot)");
  sweep->add_option(
      "--shard", args->shard,
      "Run only shard K of N (tasks balanced by expected cost, the same split on every machine; default "
      "folder results/<name>/shard-K-of-N); join with `clogmap merge`");
  sweep->callback([args, &exit_status] { exit_status = sweep_main(*args); });

  auto dir = std::make_shared<std::string>();
  CLI::App* status = app.add_subcommand(
      "status", "Done / pending / failed tasks per grid point of a sweep folder; per shard (and its SLURM jobs) "
                "for a folder split by `clogmap slurm`");
  status->add_option("dir", *dir, "Sweep output folder")->required();
  status->callback([dir, &exit_status] { exit_status = status_main(*dir); });

  auto merge_out = std::make_shared<std::string>();
  auto merge_in = std::make_shared<std::vector<std::string>>();
  CLI::App* merge = app.add_subcommand(
      "merge", "Join the journals of sweep shards (same spec) into one folder and write its outputs");
  merge->add_option("--out", *merge_out, "Folder of the merged sweep (created, or extended if it holds the same spec)")
      ->required();
  merge->add_option("shards", *merge_in, "Shard folders")->required();
  merge->callback([merge_out, merge_in, &exit_status] { exit_status = merge_main(*merge_out, *merge_in); });
}

}  // namespace clogmap::cli
