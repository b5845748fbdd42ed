// `clogmap slurm SPEC --out DIR --shards N`: the sweep as a SLURM job array (one array task
// per shard, resuming from its journal) plus a merge job; `--submit` hands both to sbatch.
// Run again for the same DIR, it writes and submits only the shards that are unfinished and
// not already queued or running.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <regex>
#include <cctype>
#include <set>

#include "cli/commands.hpp"
#include "cli/slurm.hpp"
#include "sweep/cluster.hpp"
#include "sweep/cost.hpp"
#include "sweep/folder.hpp"
#include "sweep/journal.hpp"

namespace clogmap::cli {
namespace {

namespace fs = std::filesystem;
using config::InputError;

// SLURM's own limit on array indices (MaxArraySize, 1001 by default).
constexpr std::size_t kMaxShards = 1000;
// --time = kTimeMargin x the heaviest shard's expected wall time + kTimeSlack_s (sweep/cost.hpp
// and docs/sweep.md: measured wall / expected ranged 0.5-4.4 on the development machine).
constexpr double kTimeMargin = 3.0;
constexpr double kTimeSlack_s = 600.0;
// A month: a site that grants an array task more is not likely to exist, so a longer --time is a
// cost model fed a typo or a split into too few shards, and is refused unless --yes.
constexpr double kMaxPlausibleTime_s = 30.0 * 86400.0;

struct CommandResult {
  int status = -1;
  std::string out;
};

// Runs a shell command line and captures its stdout; stderr passes through.
CommandResult capture(const std::string& command) {
  CommandResult r;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe.get())) > 0) r.out.append(buffer, n);
  const int raw = ::pclose(pipe.release());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

bool have_program(const char* name) {
  return capture(std::string("command -v ") + name + " >/dev/null 2>&1 && echo yes").out == "yes\n";
}

// "1-4", "2,4", "1-3,5".
std::string ranges_text(const std::vector<std::size_t>& sorted) {
  std::string out;
  for (std::size_t i = 0; i < sorted.size();) {
    std::size_t j = i;
    while (j + 1 < sorted.size() && sorted[j + 1] == sorted[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + std::to_string(sorted[i]);
    if (j > i) out += "-" + std::to_string(sorted[j]);
    i = j + 1;
  }
  return out;
}

// SLURM's D-HH:MM:SS, rounded up to whole minutes.
std::string slurm_time(double seconds) {
  const long minutes = std::max(1L, static_cast<long>(std::ceil(seconds / 60.0)));
  char buffer[32];
  if (minutes >= 24 * 60)
    std::snprintf(buffer, sizeof buffer, "%ld-%02ld:%02ld:00", minutes / 1440, minutes / 60 % 24, minutes % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%02ld:%02ld:00", minutes / 60, minutes % 60);
  return buffer;
}

struct SlurmArgs {
  std::string spec_path, out, time, partition, account;
  std::size_t shards = 0;
  int cpus_per_task = 1;
  bool submit = false, yes = false;
};

// Seconds of a SLURM time limit already matched against check_args' pattern: "M", "M:S",
// "H:M:S", "D-H", "D-H:M", "D-H:M:S".
double slurm_seconds(const std::string& text) {
  const std::size_t dash = text.find('-');
  const double days = dash == std::string::npos ? 0.0 : std::stod(text.substr(0, dash));
  std::vector<double> parts;
  for (std::size_t from = dash == std::string::npos ? 0 : dash + 1;;) {
    const std::size_t colon = text.find(':', from);
    parts.push_back(std::stod(text.substr(from, colon == std::string::npos ? std::string::npos : colon - from)));
    if (colon == std::string::npos) break;
    from = colon + 1;
  }
  if (dash != std::string::npos) {  // D-H[:M[:S]]
    const double units[] = {3600.0, 60.0, 1.0};
    double s = days * 86400.0;
    for (std::size_t i = 0; i < parts.size() && i < 3; ++i) s += parts[i] * units[i];
    return s;
  }
  if (parts.size() == 1) return parts[0] * 60.0;                                   // M
  if (parts.size() == 2) return parts[0] * 60.0 + parts[1];                         // M:S
  return parts[0] * 3600.0 + parts[1] * 60.0 + parts[2];                            // H:M:S
}

std::string job_name(const sweep::SweepSpec& spec) { return "clogmap-" + spec.name; }

std::string directives(const SlurmArgs& args, const std::string& name, const fs::path& dir, int cpus,
                       const std::string& time, const std::string& log) {
  std::string out = "#SBATCH --job-name=" + name + "\n#SBATCH --cpus-per-task=" + std::to_string(cpus) +
                    "\n#SBATCH --time=" + time + "\n#SBATCH --chdir=" + dir.string() + "\n#SBATCH --output=" +
                    (dir / "slurm" / "logs" / log).string() + "\n#SBATCH --open-mode=append\n";
  if (!args.partition.empty()) out += "#SBATCH --partition=" + args.partition + "\n";
  if (!args.account.empty()) out += "#SBATCH --account=" + args.account + "\n";
  return out;
}

std::string array_script(const SlurmArgs& args, const sweep::SweepSpec& spec, const fs::path& dir,
                         const std::vector<std::size_t>& shards, const std::string& time, const std::string& cost) {
  const std::string n = std::to_string(args.shards);
  return "#!/bin/bash\n"
         "# Written by `clogmap slurm` for sweep '" + spec.name + "' (spec " + spec.hash + "): array task K runs\n"
         "# shard K of " + n + " into DIR/shard-K-of-" + n + "/ with SLURM_CPUS_PER_TASK threads; a shard whose\n"
         "# journal exists resumes from it (finished tasks are never rerun). Submit with DIR/slurm/merge.sbatch\n"
         "# after it (see that file), or let `clogmap slurm ... --submit` do both.\n"
         "# " + cost + "\n"
         "#SBATCH --array=" + ranges_text(shards) + "\n" +
         directives(args, job_name(spec), dir, args.cpus_per_task, time, "shard-%a-of-" + n + ".out") +
         "set -euo pipefail\n"
         "clogmap=" + shell_quote(binary_path()) + "\n"
         "dir=" + shell_quote(dir.string()) + "\n"
         "k=$SLURM_ARRAY_TASK_ID\n"
         "# --yes: the cost above was printed when `clogmap slurm` wrote this file; a shard never stops\n"
         "# at the gate that asks an interactive sweep to confirm a core-week.\n"
         "exec \"$clogmap\" sweep \"$dir/spec.json\" --out \"$dir/shard-$k-of-" + n + "\" --shard \"$k/" + n +
         "\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" --yes\n";
}

std::string merge_script(const SlurmArgs& args, const sweep::SweepSpec& spec, const fs::path& dir) {
  const std::string n = std::to_string(args.shards);
  return "#!/bin/bash\n"
         "# Written by `clogmap slurm` for sweep '" + spec.name + "': joins the shards' journals into DIR and\n"
         "# writes " + (spec.boundary ? "results.h5 and boundary.csv" : "results.h5, phase_diagram.csv and phase_diagram.svg") +
         " there. Submit it after the array:\n"
         "#   sbatch --dependency=afterany:ARRAY_JOB_ID " + (dir / "slurm" / "merge.sbatch").string() + "\n"
         "# afterany: it also runs when a shard failed, was cancelled or hit its time limit; it then lists\n"
         "# the unfinished shards, exits 1, and `clogmap slurm` run again submits just those.\n" +
         directives(args, job_name(spec) + "-merge", dir, 1, "00:30:00", "merge.out") +
         "set -uo pipefail\n"
         "clogmap=" + shell_quote(binary_path()) + "\n"
         "dir=" + shell_quote(dir.string()) + "\n"
         "\"$clogmap\" status \"$dir\"\n"
         "shards=()\n"
         "for k in $(seq 1 " + n + "); do\n"
         "  if [[ -s $dir/shard-$k-of-" + n + "/journal.log ]]; then shards+=(\"$dir/shard-$k-of-" + n + "\"); fi\n"
         "done\n"
         "if (( ${#shards[@]} == 0 )); then echo \"clogmap merge: no shard of $dir has started\" >&2; exit 1; fi\n"
         "exec \"$clogmap\" merge --out \"$dir\" \"${shards[@]}\"\n";
}

// Refuses what would break a #SBATCH line or the scripts' quoting.
void check_args(const SlurmArgs& args, std::size_t tasks, const fs::path& dir) {
  if (args.shards < 1 || args.shards > kMaxShards)
    throw InputError("--shards", "must be in 1.." + std::to_string(kMaxShards) + " (SLURM's MaxArraySize), got " +
                                     std::to_string(args.shards));
  if (args.shards > tasks)
    throw InputError("--shards", std::to_string(args.shards) + " shards for " + std::to_string(tasks) +
                                     " tasks would leave shards empty");
  if (args.cpus_per_task < 1) throw InputError("--cpus-per-task", "must be >= 1");
  static const std::regex kTime("([0-9]+-)?[0-9]+(:[0-9]+){0,2}");
  if (!args.time.empty() && !std::regex_match(args.time, kTime))
    throw InputError("--time", "expected SLURM's MM, HH:MM:SS or D-HH:MM:SS, got \"" + args.time + "\"");
  static const std::regex kName("[A-Za-z0-9_.,-]+");
  if (!args.partition.empty() && !std::regex_match(args.partition, kName))
    throw InputError("--partition", "\"" + args.partition + "\" is not a partition name");
  if (!args.account.empty() && !std::regex_match(args.account, kName))
    throw InputError("--account", "\"" + args.account + "\" is not an account name");
  if (dir.string().find_first_of(" \t\n%'\"\\$`") != std::string::npos)
    throw InputError("--out", "#SBATCH lines cannot hold the path " + dir.string() + " (spaces, quotes, % or $)");
}

std::string sbatch(const std::vector<std::string>& words) {
  std::string command = "sbatch --parsable";
  for (const std::string& w : words) command += " " + shell_quote(w);
  const CommandResult r = capture(command);
  if (r.status != 0) throw std::runtime_error("sbatch failed (exit " + std::to_string(r.status) + "): " + command);
  return r.out.substr(0, r.out.find_first_of(";\n"));  // "123" or "123;cluster"
}

int slurm_main(const SlurmArgs& args) {
  // Everything is checked before the first file is written (exit 2, nothing written).
  const sweep::SweepSpec spec = sweep::load_spec(args.spec_path);
  if (args.shards > 1 && spec.boundary && spec.boundary->strategy == sweep::BoundaryStrategy::joint)
    throw InputError("--shards", "boundary.strategy joint plans each round from every outer point's runs, which "
                                 "no shard's journal holds; use --shards 1");
  const sweep::TaskSet tasks = sweep::expand_tasks(spec);
  fs::path dir = fs::absolute(args.out).lexically_normal();
  if (!dir.has_filename()) dir = dir.parent_path();  // "runs/x/" -> "runs/x"
  check_args(args, tasks.tasks.size(), dir);
  const sweep::HeldSweep held =
      sweep::check_directory(spec, dir, /*restart=*/false, /*resume=*/false, /*restart_available=*/false);
  if (fs::exists(dir)) {
    const std::optional<std::size_t> existing = sweep::shard_count_in(dir);
    if (existing && *existing != args.shards)
      throw InputError("--shards", dir.string() + " holds shards of " + std::to_string(*existing) +
                                       "; use --shards " + std::to_string(*existing) +
                                       " (or another --out for a new split)");
  }

  // What is left and the time limit it needs, from the journals alone, so that an implausible
  // limit is refused before anything is written too.
  const sweep::ClusterProgress progress = sweep::cluster_progress(spec, tasks, dir, args.shards);
  const std::optional<std::vector<QueuedJob>> queue = queued_jobs(dir);
  std::set<std::size_t> in_flight;
  std::set<std::string> in_flight_arrays;
  if (queue)
    for (const QueuedJob& job : *queue)
      if (job.shard) {
        in_flight.insert(*job.shard);
        in_flight_arrays.insert(job.array_job_id);
      }

  std::vector<std::size_t> to_run;
  double heaviest_s = 0, total_s = 0, left_s = 0;
  for (const sweep::ShardProgress& s : progress.shards) {
    total_s += s.cost_s;
    left_s += s.pending_cost_s;
    if (s.finished() || in_flight.count(s.shard)) continue;
    to_run.push_back(s.shard);
    // A shard's wall time: its work over its cores, but never less than its longest task.
    heaviest_s = std::max(heaviest_s, std::max(s.pending_cost_s / args.cpus_per_task, s.longest_pending_s));
  }
  const double scale = progress.measured_over_expected.value_or(1.0);
  const std::string time = !args.time.empty() ? args.time : slurm_time(kTimeMargin * scale * heaviest_s + kTimeSlack_s);
  std::string cost = "expected cost " + duration_text(total_s) + " of one core in all, " + duration_text(left_s) +
                     " left; heaviest shard to run " + duration_text(heaviest_s) + " on " +
                     std::to_string(args.cpus_per_task) + " CPU(s)";
  if (progress.measured_over_expected) {
    char ratio[32];
    std::snprintf(ratio, sizeof ratio, "%.2f", scale);
    cost += "; measured/expected up to " + std::string(ratio) + " over " + std::to_string(progress.measured_tasks) +
            " finished tasks, applied";
  }
  if (args.time.empty()) cost += "; --time " + time + " = 3 x that + 10 min";
  if (!args.yes && slurm_seconds(time) > kMaxPlausibleTime_s)
    throw InputError("--time", (args.time.empty() ? "the computed limit " + time + " (3 x the heaviest shard's " +
                                                        duration_text(heaviest_s) + " + 10 min)"
                                                  : time) +
                                   " is " + sweep::wall_time_text(slurm_seconds(time)) +
                                   ", beyond any plausible site limit (30 days); " +
                                   (args.time.empty() ? "use more --shards or --cpus-per-task, or " : "") +
                                   "pass --yes to write it anyway");

  // Then the scripts, and the submission if asked for.
  fs::create_directories(dir / "slurm" / "logs");
  // The shards' folders take the extended spec from DIR/spec.json when they run.
  sweep::claim_folder(spec, dir, held);
  sweep::write_shard_count(dir, args.shards);

  const fs::path array_file = dir / "slurm" / "array.sbatch", merge_file = dir / "slurm" / "merge.sbatch";
  if (!to_run.empty()) sweep::write_file_atomic(array_file, array_script(args, spec, dir, to_run, time, cost));
  sweep::write_file_atomic(merge_file, merge_script(args, spec, dir));
  const std::string units = spec.boundary ? " outer points (searches of up to " +
                                               std::to_string(spec.boundary->settings.max_runs) + " runs)"
                                         : " tasks";
  std::fprintf(stderr, "clogmap slurm: sweep '%s', %zu%s in %zu shards%s; %s\n", spec.name.c_str(),
               tasks.tasks.size(), units.c_str(), args.shards,
               held.extension.empty() ? "" : ("; extending: " + held.extension).c_str(), cost.c_str());
  std::vector<std::size_t> flying(in_flight.begin(), in_flight.end());
  if (!flying.empty())
    std::fprintf(stderr, "clogmap slurm: shards %s are queued or running already: not submitted again\n",
                 ranges_text(flying).c_str());
  if (to_run.empty() && flying.empty())
    std::fprintf(stderr, "clogmap slurm: every shard is finished; only the merge is left\n");
  else if (!to_run.empty())
    std::fprintf(stderr, "clogmap slurm: wrote %s (shards %s) and %s\n", array_file.c_str(),
                 ranges_text(to_run).c_str(), merge_file.c_str());

  if (!args.submit) {
    if (!to_run.empty())
      std::printf("submit with: jid=$(sbatch --parsable %s) && sbatch --dependency=afterany:$jid %s\n",
                  shell_quote(array_file.string()).c_str(), shell_quote(merge_file.string()).c_str());
    else
      std::printf("merge with: sbatch %s\n", shell_quote(merge_file.string()).c_str());
    return 0;
  }
  if (!have_program("sbatch")) {
    std::fprintf(stderr, "clogmap slurm: --submit: sbatch is not installed here\n");
    return 1;
  }
  std::vector<std::string> after(in_flight_arrays.begin(), in_flight_arrays.end());
  if (!to_run.empty()) {
    const std::string array_id = sbatch({array_file.string()});
    std::printf("array job %s: shards %s\n", array_id.c_str(), ranges_text(to_run).c_str());
    after.push_back(array_id);
  }
  std::vector<std::string> merge_words;
  if (!after.empty()) {
    std::string dependency = "--dependency=afterany";
    for (const std::string& id : after) dependency += ":" + id;
    merge_words.push_back(dependency);
  }
  merge_words.push_back(merge_file.string());
  std::printf("merge job %s\n", sbatch(merge_words).c_str());
  return 0;
}

}  // namespace

std::string shell_quote(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:") ==
                           std::string::npos)
    return text;
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string duration_text(double seconds) {
  const long s = static_cast<long>(std::ceil(std::max(0.0, seconds)));
  char buffer[32];
  if (s >= 86400)
    std::snprintf(buffer, sizeof buffer, "%ldd%02ldh", s / 86400, s / 3600 % 24);
  else if (s >= 3600)
    std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else
    std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  return buffer;
}

std::optional<std::vector<QueuedJob>> queued_jobs(const fs::path& dir) {
  if (!have_program("squeue")) return std::nullopt;
  // %F array job id, %K array task id ("N/A" for a plain job), %T state, %j name, %Z workdir.
  const CommandResult r = capture("squeue --noheader --array --format='%F|%K|%T|%j|%Z' 2>/dev/null");
  if (r.status != 0) return std::nullopt;
  std::error_code ec;
  const fs::path want = fs::weakly_canonical(dir, ec);
  std::vector<QueuedJob> jobs;
  std::size_t start = 0;
  while (start < r.out.size()) {
    const std::size_t end = std::min(r.out.find('\n', start), r.out.size());
    const std::string line = r.out.substr(start, end - start);
    start = end + 1;
    std::vector<std::string> field;
    std::size_t from = 0;
    for (std::size_t bar; (bar = line.find('|', from)) != std::string::npos; from = bar + 1)
      field.push_back(line.substr(from, bar - from));
    field.push_back(line.substr(from));
    if (field.size() != 5 || field[3].rfind("clogmap-", 0) != 0) continue;
    if (fs::weakly_canonical(field[4], ec) != want) continue;
    QueuedJob job{field[0], std::nullopt, field[2]};
    if (!field[1].empty() && std::isdigit(static_cast<unsigned char>(field[1][0])))
      job.shard = std::stoul(field[1]);
    jobs.push_back(job);
  }
  return jobs;
}

std::string cluster_status_text(const sweep::SweepSpec& spec, const sweep::TaskSet& tasks, const fs::path& dir,
                                std::size_t shards) {
  const sweep::ClusterProgress progress = sweep::cluster_progress(spec, tasks, dir, shards);
  const std::optional<std::vector<QueuedJob>> queue = queued_jobs(dir);
  std::string out = "sweep " + spec.name + " split into " + std::to_string(shards) + " shards in " + dir.string() + "\n";
  out += std::string("shard\t") + (spec.boundary ? "points" : "tasks") + "\tdone\tpending\tfailed\texpected_left\tslurm\n";
  std::vector<std::size_t> unfinished;
  for (const sweep::ShardProgress& s : progress.shards) {
    std::string state = queue ? "-" : "(no squeue)";
    if (queue)
      for (const QueuedJob& job : *queue)
        if (job.shard == s.shard) state = job.state + " (job " + job.array_job_id + "_" + std::to_string(s.shard) + ")";
    if (!s.finished()) unfinished.push_back(s.shard);
    out += std::to_string(s.shard) + "\t" + std::to_string(s.tasks) + "\t" + std::to_string(s.done) + "\t" +
           std::to_string(s.tasks - s.done) + "\t" + std::to_string(s.failed) + "\t" +
           duration_text(s.pending_cost_s) + "\t" + state + "\n";
  }
  if (queue)
    for (const QueuedJob& job : *queue)
      if (!job.shard) out += "merge job " + job.array_job_id + ": " + job.state + "\n";
  if (unfinished.empty()) {
    out += "every shard is finished\n";
  } else {
    out += "unfinished shards: " + ranges_text(unfinished) + "; resubmit them with: clogmap slurm " +
           shell_quote((dir / sweep::kSpecFile).string()) + " --out " + shell_quote(dir.string()) + " --shards " +
           std::to_string(shards) + " --submit\n";
  }
  return out;
}

void add_slurm_command(CLI::App& app, int& exit_status) {
  auto args = std::make_shared<SlurmArgs>();
  CLI::App* cmd = app.add_subcommand(
      "slurm", "Write (and with --submit, submit) the sweep as a SLURM job array of balanced shards plus a merge job");
  cmd->add_option("spec", args->spec_path, "Sweep spec JSON")->required();
  cmd->add_option("--out", args->out, "Sweep folder: shards in DIR/shard-K-of-N/, scripts in DIR/slurm/, results in DIR")
      ->required();
  cmd->add_option("--shards", args->shards, "Number of shards = array tasks (balanced by expected cost)")->required();
  cmd->add_option("--cpus-per-task", args->cpus_per_task, "CPUs (threads) per array task (default 1)");
  cmd->add_option("--time", args->time,
                  "Time limit per array task (SLURM format; default 3 x the heaviest shard's expected time + 10 min)");
  cmd->add_option("--partition", args->partition, "SLURM partition");
  cmd->add_option("--account", args->account, "SLURM account");
  cmd->add_flag("--submit", args->submit, "Run sbatch for the array and the merge job and print their job ids");
  cmd->add_flag("--yes", args->yes,
                "Write a --time (given or computed) beyond 30 days, which no site grants (refused without it)");
  cmd->callback([args, &exit_status] { exit_status = guarded("slurm", [&] { return slurm_main(*args); }); });
}

}  // namespace clogmap::cli
