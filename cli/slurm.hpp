// SLURM for `clogmap slurm` and `clogmap status`: what squeue says about a sweep folder's jobs,
// and the per-shard table of a folder split into shards.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sweep/spec.hpp"
#include "sweep/tasks.hpp"

namespace clogmap::cli {

struct QueuedJob {
  std::string array_job_id;        // the array's id ("123"); the job's own id for a plain job
  std::optional<std::size_t> shard;  // array task id = shard K; nullopt for the merge job
  std::string state;               // PENDING, RUNNING, COMPLETING, ...
};

// The jobs squeue lists with DIR as their working directory and a clogmap job name; nullopt
// when squeue is not installed or does not answer (no SLURM here).
std::optional<std::vector<QueuedJob>> queued_jobs(const std::filesystem::path& dir);

// One line per shard (tasks, done, pending, failed, expected cost left, SLURM state), then
// the unfinished shards and the command that resubmits them.
std::string cluster_status_text(const sweep::SweepSpec& spec, const sweep::TaskSet& tasks,
                                const std::filesystem::path& dir, std::size_t shards);

// "12m30s", "3h05m", "2d04h": a duration for people.
std::string duration_text(double seconds);

// A path as one shell word.
std::string shell_quote(const std::string& text);

}  // namespace clogmap::cli
