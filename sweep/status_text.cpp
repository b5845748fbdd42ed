#include "sweep/status_text.hpp"

#include <cstdio>
#include <map>
#include <unordered_set>

#include "config/run_config_json.hpp"
#include "sweep/aggregate.hpp"
#include "sweep/boundary.hpp"
#include "sweep/checkpoint.hpp"
#include "sweep/folder.hpp"
#include "sweep/hash.hpp"
#include "sweep/task_status.hpp"

namespace clogmap::sweep {

namespace fs = std::filesystem;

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
