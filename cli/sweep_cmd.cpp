// `clogmap sweep` (run, resume, validate a sweep) and `clogmap status DIR`.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>

#include "cli/commands.hpp"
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
}

// Installs SIGINT/SIGTERM handlers for its lifetime.
class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;  // a journal write in progress completes
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

std::string shell_quote(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:") ==
                           std::string::npos)
    return text;
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

struct SweepArgs {
  std::string spec_path;
  std::string out;
  int threads = 0;
  bool resume = false, restart = false, validate = false, quiet = false;
};

int sweep_main(const SweepArgs& args) {
  using sweep::SweepSpec;
  SweepSpec spec;
  sweep::TaskSet tasks;
  try {
    if (!args.spec_path.empty()) spec = sweep::load_spec(args.spec_path);
    else if (args.resume && !args.out.empty()) spec = sweep::load_spec((fs::path(args.out) / sweep::kSpecFile).string());
    else spec = sweep::parse_spec(sweep::default_spec_json());
    tasks = sweep::expand_tasks(spec);
  } catch (const config::InputError& e) {
    std::fprintf(stderr, "clogmap sweep: %s\n", e.what());
    return 2;
  }
  const std::size_t total = tasks.tasks.size();
  if (args.validate) {
    std::printf("%s: valid sweep '%s' (spec %s): %zu grid points x %d repetitions = %zu tasks\n",
                args.spec_path.empty() ? "built-in spec" : args.spec_path.c_str(), spec.name.c_str(),
                spec.hash.c_str(), tasks.points.size(), spec.repetitions, total);
    return 0;
  }

  sweep::SweepOptions options;
  options.dir = args.out.empty() ? fs::path("results") / spec.name : fs::path(args.out);
  options.threads = args.threads > 0 ? args.threads : sweep::default_threads();
  options.restart = args.restart;
  options.resume = args.resume;
  options.show_progress = !args.quiet;
  options.cancel = &g_cancel;
  std::string resume_command = "clogmap sweep";
  if (!args.spec_path.empty()) resume_command += " " + shell_quote(args.spec_path);
  resume_command += " --out " + shell_quote(options.dir.string());
  if (args.threads > 0) resume_command += " --threads " + std::to_string(args.threads);

  sweep::SweepOutcome outcome;
  {
    g_cancel = false;
    g_signal = 0;
    const SignalGuard guard;
    try {
      std::fprintf(stderr, "clogmap sweep: '%s', %zu tasks (%zu grid points x %d repetitions) into %s on %d thread(s)\n",
                   spec.name.c_str(), total, tasks.points.size(), spec.repetitions, options.dir.c_str(),
                   options.threads);
      outcome = sweep::run_sweep(spec, tasks, options);
    } catch (const config::InputError& e) {
      std::fprintf(stderr, "clogmap sweep: %s\n", e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "clogmap sweep: error: %s\n", e.what());
      return 1;
    }
  }
  if (outcome.discarded > 0)
    std::fprintf(stderr, "clogmap sweep: discarded %zu damaged journal line(s); those tasks run again\n",
                 outcome.discarded);
  const std::size_t done = outcome.done_before + outcome.run.finished;
  if (g_signal != 0 || !outcome.complete) {
    const int sig = g_signal != 0 ? g_signal : SIGINT;
    std::fprintf(stderr, "clogmap sweep: interrupted by %s: %zu/%zu tasks done and journalled in %s\n",
                 sig == SIGTERM ? "SIGTERM" : "SIGINT", done, total, options.dir.c_str());
    std::fprintf(stderr, "resume with: %s\n", resume_command.c_str());
    return 128 + sig;
  }
  std::fprintf(stderr, "clogmap sweep: %zu/%zu tasks done (%zu ran now, %zu already in the journal)", done, total,
               outcome.run.finished, outcome.done_before);
  if (outcome.failed_total > 0)
    std::fprintf(stderr, "; %zu failed (recorded as results, not retried; --restart reruns everything)",
                 outcome.failed_total);
  std::fprintf(stderr, "\n");
  std::printf("results in %s: results.h5, phase_diagram.csv, phase_diagram.svg\n", options.dir.c_str());
  return 0;
}

int status_main(const std::string& dir) {
  try {
    const sweep::SweepSpec spec = sweep::load_spec((fs::path(dir) / sweep::kSpecFile).string());
    const sweep::TaskSet tasks = sweep::expand_tasks(spec);
    std::fputs(sweep::status_text(spec, tasks, sweep::read_journal(fs::path(dir) / sweep::kJournalFile)).c_str(),
               stdout);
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
  sweep->add_option("--threads", args->threads, "Worker threads (default OMP_NUM_THREADS, SLURM_CPUS_PER_TASK, all cores)")
      ->check(CLI::PositiveNumber);
  CLI::Option* resume = sweep->add_flag("--resume", args->resume,
                                        "Continue the sweep in --out (its spec.json when no SPEC is given); "
                                        "rerunning the same command resumes too");
  sweep->add_flag("--restart", args->restart, "Discard the results in the output folder, even of another spec")
      ->excludes(resume);
  sweep->add_flag("--validate", args->validate, "Only check the spec and print the task count");
  sweep->add_flag("--quiet", args->quiet, "No progress line");
  sweep->callback([args, &exit_status] { exit_status = sweep_main(*args); });

  auto dir = std::make_shared<std::string>();
  CLI::App* status = app.add_subcommand("status", "Done / pending / failed tasks per grid point of a sweep folder");
  status->add_option("dir", *dir, "Sweep output folder")->required();
  status->callback([dir, &exit_status] { exit_status = status_main(*dir); });
}

}  // namespace clogmap::cli
