// The status of a task as its journal record gives it: the engine's run statuses, and `failed`
// for a run that threw (a bad config, a disk that found no place, ...). One parser, so that no
// part of the sweep compares the text itself.
#pragma once

#include "engine/result.hpp"
#include "sweep/spec.hpp"

namespace clogmap::sweep {

enum class TaskStatus { drained, clogged, timeout, unstable, wall_stuck, failed };

const char* to_string(TaskStatus status);
TaskStatus task_status(engine::RunStatus status);

// The record's "status"; a record without one, or with a text no version wrote, is failed.
TaskStatus record_status(const json& record);

// Whether a run of this status says if its point clogs (drained, clogged, timeout, wall_stuck),
// and so counts in P(clog) and in the point's observables; unstable and failed runs do not.
bool counts_for_clogging(TaskStatus status);

// An observation of a boundary search: the run clogged, or it did not (drained, wall_stuck).
// A timeout says neither, as unstable and failed runs do not.
bool is_observation(TaskStatus status);

// The runs a sweep reports as failures (their point lacks a result it should have).
bool is_failure(TaskStatus status);

}  // namespace clogmap::sweep
