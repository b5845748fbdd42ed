#include "sweep/task_status.hpp"

#include <string>

namespace clogmap::sweep {

const char* to_string(TaskStatus status) {
  switch (status) {
    case TaskStatus::drained: return "drained";
    case TaskStatus::clogged: return "clogged";
    case TaskStatus::timeout: return "timeout";
    case TaskStatus::unstable: return "unstable";
    case TaskStatus::wall_stuck: return "wall_stuck";
    case TaskStatus::failed: return "failed";
  }
  return "failed";
}

TaskStatus task_status(engine::RunStatus status) {
  switch (status) {
    case engine::RunStatus::drained: return TaskStatus::drained;
    case engine::RunStatus::clogged: return TaskStatus::clogged;
    case engine::RunStatus::timeout: return TaskStatus::timeout;
    case engine::RunStatus::unstable: return TaskStatus::unstable;
    case engine::RunStatus::wall_stuck: return TaskStatus::wall_stuck;
  }
  return TaskStatus::failed;
}

TaskStatus record_status(const json& record) {
  if (!record.is_object()) return TaskStatus::failed;
  const auto it = record.find("status");
  if (it == record.end() || !it->is_string()) return TaskStatus::failed;
  const std::string& text = it->get_ref<const std::string&>();
  for (const TaskStatus s : {TaskStatus::drained, TaskStatus::clogged, TaskStatus::timeout, TaskStatus::unstable,
                             TaskStatus::wall_stuck})
    if (text == to_string(s)) return s;
  return TaskStatus::failed;
}

bool counts_for_clogging(TaskStatus status) {
  return status == TaskStatus::drained || status == TaskStatus::clogged || status == TaskStatus::timeout ||
         status == TaskStatus::wall_stuck;
}

bool is_observation(TaskStatus status) {
  return status == TaskStatus::drained || status == TaskStatus::clogged || status == TaskStatus::wall_stuck;
}

bool is_failure(TaskStatus status) { return status == TaskStatus::failed || status == TaskStatus::unstable; }

}  // namespace clogmap::sweep
