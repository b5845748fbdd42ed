#include "sweep/scheduler.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>

#include "config/run_config_json.hpp"
#include "engine/run.hpp"
#include "sweep/hash.hpp"

namespace clogmap::sweep {
namespace {

using Clock = std::chrono::steady_clock;

int positive_env(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr) return 0;
  char* end = nullptr;
  const long n = std::strtol(text, &end, 10);  // "4,2" (nested OpenMP) reads as 4
  return end != text && n > 0 && n < 100000 ? static_cast<int>(n) : 0;
}

std::string clock_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600)
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  return buffer;
}

// One line on stderr: rewritten in place on a terminal, a new line every 10 s otherwise
// (logs of batch jobs stay readable).
class Progress {
 public:
  Progress(const SchedulerOptions& options, double total_cost, int slots)
      : options_(options),
        tty_(::isatty(STDERR_FILENO) != 0),
        total_cost_(total_cost),
        in_flight_(std::make_unique<std::atomic<std::uint64_t>[]>(static_cast<std::size_t>(slots))),
        slots_(slots),
        start_(Clock::now()) {
    for (int i = 0; i < slots; ++i) in_flight_[i] = 0;
  }

  std::atomic<std::uint64_t>* slot(int thread) { return &in_flight_[thread]; }
  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  void task_done(double cost, bool failed, std::uint64_t steps) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    failed_ += failed ? 1 : 0;
    done_cost_ += cost;
    steps_ += steps;
    print_locked(false);
  }
  void tick() {
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);  // never stall a worker
    if (lock.owns_lock()) print_locked(false);
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    print_locked(true);
    if (options_.show_progress && tty_) std::fputc('\n', stderr);
  }

 private:
  void print_locked(bool force) {
    if (!options_.show_progress) return;
    const double t = elapsed();
    if (!force && t - last_print_ < (tty_ ? 0.25 : 10.0)) return;
    last_print_ = t;
    std::uint64_t steps = steps_;
    for (int i = 0; i < slots_; ++i) steps += in_flight_[i].load(std::memory_order_relaxed);
    // Expected cost left, this call's runs and what a search's budget holds beyond them, at the
    // wall time per expected cost measured so far; before the first run ends, at the cost
    // model's rate on the threads in use ("~").
    const double left = total_cost_ + options_.cost_after_s - done_cost_;
    const bool measured = done_cost_ > 0;
    const double eta = measured ? t * left / done_cost_ : left / slots_;
    std::string eta_text = left <= 0 ? "0m00s" : clock_text(eta);
    if (left > 0 && !measured) eta_text.insert(0, 1, '~');
    const bool search = !options_.context.empty();
    std::fprintf(stderr, "%ssweep: %s%s%zu/%zu %s, %zu failed, elapsed %s, ETA %s%s, %.3g particle-steps/s%s",
                 tty_ ? "\r" : "", options_.context.c_str(), search ? ", " : "", options_.done_before + done_,
                 options_.total_tasks, search ? "runs of the budget" : "done", options_.failed_before + failed_,
                 clock_text(t).c_str(), search ? "<= " : "", eta_text.c_str(),
                 t > 0 ? static_cast<double>(steps) / t : 0.0, tty_ ? "\x1b[K" : "\n");
    std::fflush(stderr);
  }

  const SchedulerOptions& options_;
  const bool tty_;
  const double total_cost_;
  std::unique_ptr<std::atomic<std::uint64_t>[]> in_flight_;  // particle steps of running tasks
  const int slots_;
  const Clock::time_point start_;
  std::mutex mutex_;
  std::size_t done_ = 0, failed_ = 0;
  double done_cost_ = 0.0;
  std::uint64_t steps_ = 0;
  double last_print_ = -1e9;
};

}  // namespace

int default_threads() {
  if (const int n = positive_env("OMP_NUM_THREADS")) return n;
  if (const int n = positive_env("SLURM_CPUS_PER_TASK")) return n;
  return std::max(1, omp_get_num_procs());
}

json task_record(const Task& task, const json& result, TaskStatus status, const std::string& error) {
  json record = {{"id", hex64(task.id)}, {"index", task.index},         {"point", task.point}, {"repetition", task.repetition},
                 {"seed", task.seed},    {"status", to_string(status)}, {"result", result}};
  if (!error.empty()) record["error"] = error;
  return record;
}

json run_task(const Task& task, const json& run_config, const std::atomic<bool>* cancel,
              const std::function<void(std::uint64_t)>& on_steps, const CheckpointStore* checkpoints,
              double checkpoint_interval_s, std::uint64_t* steps_this_call) {
  engine::RunHooks hooks;
  hooks.cancel = cancel;
  // A resumed run counts its steps from where it resumed, so that the progress line's rate is
  // this call's.
  std::uint64_t steps_before = 0;
  bool first_progress = true;
  const std::string task_name = "task " + std::to_string(task.index) + " (" + hex64(task.id) + ")";
  std::string resume;
  if (checkpoints != nullptr) {
    std::string why;
    if (std::optional<std::string> state = checkpoints->load(task, run_config, why))
      resume = std::move(*state);
    else if (!why.empty())
      std::fprintf(stderr, "clogmap sweep: the checkpoint of %s is %s: the run starts over\n", task_name.c_str(),
                   why.c_str());
    hooks.checkpoint_interval_s = checkpoint_interval_s;
    hooks.on_checkpoint = [&](const std::string& state, const engine::RunProgress& at) {
      try {
        checkpoints->save(task, run_config, state, at);
      } catch (const std::exception& e) {  // the run goes on; only its progress is unsaved
        std::fprintf(stderr, "clogmap sweep: cannot checkpoint %s: %s\n", task_name.c_str(), e.what());
      }
    };
  }
  hooks.on_progress = [&](const engine::RunProgress& p) {
    if (first_progress && !resume.empty()) steps_before = p.particle_steps;
    first_progress = false;
    if (on_steps) on_steps(p.particle_steps - steps_before);
  };
  try {
    const engine::RunConfig config = config::to_run_config(run_config);
    engine::RunResult result;
    try {
      result = engine::run(config, hooks, resume);
    } catch (const std::runtime_error& e) {
      // A state this build cannot continue (another build's, or damaged past its checksum).
      if (resume.empty() || std::string_view(e.what()).rfind("run state:", 0) != 0) throw;
      std::fprintf(stderr, "clogmap sweep: the checkpoint of %s cannot be used (%s): the run starts over\n",
                   task_name.c_str(), e.what());
      resume.clear();
      result = engine::run(config, hooks);
    }
    const TaskStatus status = task_status(result.status);
    if (steps_this_call != nullptr) *steps_this_call = result.particle_steps - std::min(steps_before, result.particle_steps);
    json result_json = config::result_to_json(result, run_config);
    // Per-particle exit details and the config (the task id stands for it) would multiply the
    // journal's size; the exit times stay.
    result_json.erase("exits");
    result_json.erase("config");
    return task_record(task, result_json, status,
                       result.status == engine::RunStatus::unstable ? result.unstable_reason : "");
  } catch (const engine::RunCancelled&) {
    throw;
  } catch (const std::exception& e) {
    return task_record(task, nullptr, TaskStatus::failed, e.what());
  } catch (...) {
    return task_record(task, nullptr, TaskStatus::failed, "unknown exception");
  }
}

SchedulerReport run_tasks(const TaskSet& tasks, std::vector<const Task*> pending, Journal& journal,
                          const SchedulerOptions& options) {
  // Longest first keeps a long low-g run from starting last and idling the other cores.
  std::stable_sort(pending.begin(), pending.end(), [](const Task* a, const Task* b) {
    return a->expected_cost_s != b->expected_cost_s ? a->expected_cost_s > b->expected_cost_s : a->index < b->index;
  });
  const int threads =
      std::max(1, std::min<int>(options.threads, static_cast<int>(std::max<std::size_t>(1, pending.size()))));
  double total_cost = 0.0;
  for (const Task* t : pending) total_cost += t->expected_cost_s;

  std::atomic<bool> local_cancel{false};
  std::atomic<bool>* cancel = options.cancel != nullptr ? options.cancel : &local_cancel;
  Progress progress(options, total_cost, threads);
  SchedulerReport report;
  std::mutex report_mutex;
  std::string io_error;

  const long n = static_cast<long>(pending.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < n; ++i) {
    if (cancel->load()) continue;  // stop handing out tasks; the loop drains quickly
    const Task& task = *pending[static_cast<std::size_t>(i)];
    std::atomic<std::uint64_t>* slot = progress.slot(omp_get_thread_num());
    slot->store(0);
    json record;
    std::uint64_t steps = 0;  // run in this call: a resumed run's earlier steps are not this call's rate
    const auto run_start = Clock::now();
    try {
      record = run_task(
          task, options.run_config ? options.run_config(task) : tasks.run_config(task), cancel,
          [slot, &progress](std::uint64_t so_far) {
            slot->store(so_far, std::memory_order_relaxed);
            progress.tick();
          },
          options.checkpoints ? &*options.checkpoints : nullptr, options.checkpoint_interval_s, &steps);
    } catch (const engine::RunCancelled&) {
      slot->store(0);
      std::lock_guard<std::mutex> lock(report_mutex);
      report.cancelled = true;
      continue;
    }
    const double busy_s = std::chrono::duration<double>(Clock::now() - run_start).count();
    const bool failed = is_failure(record_status(record));
    const auto t0 = Clock::now();
    try {
      journal.append(record);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(report_mutex);
      if (io_error.empty()) io_error = e.what();
      cancel->store(true);
      continue;
    }
    const double journal_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (options.checkpoints) options.checkpoints->remove(task);  // recorded: no longer in flight
    slot->store(0);
    progress.task_done(task.expected_cost_s, failed, steps);
    std::lock_guard<std::mutex> lock(report_mutex);
    ++report.finished;
    report.failed += failed ? 1 : 0;
    report.journal_s += journal_s;
    report.busy_s += busy_s;
    report.particle_steps += steps;
  }
  progress.finish();
  report.elapsed_s = progress.elapsed();
  if (!io_error.empty()) throw std::runtime_error(io_error);
  report.cancelled = report.cancelled || (cancel->load() && report.finished < pending.size());
  return report;
}

}  // namespace clogmap::sweep
