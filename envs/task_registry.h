// The tasks this build knows, by name: each task registers itself in its own files
// (DPW_REGISTER_TASK, docs/design.md "Adding a task"); this is the schema side, seen by
// the coordinator and the worker alike (the worker's side is worker/job/task_runner.h).
#pragma once

#include <string>
#include <vector>

#include "common/job.h"

namespace dpw {

// One task as every role sees it: its schema and its env's dimensions. Value type.
struct TaskRegistration {
  // Returns the task's schema (its name, help and parameters, each written once).
  const TaskSchema& (*schema)() = nullptr;
  int obs_dim = 0;  // the env's observation dimension (Env::kObsDim)
  int act_dim = 0;  // the env's action dimension (Env::kActDim)
  // Where the task's env parameters come in the store's view columns: by increasing rank,
  // then by name. The built-in tasks keep schema 5's order (treasure_hunt 0, room3d 1).
  int view_rank = 100;
};

// Registers a task during static initialisation; aborts on a second task of one name.
class TaskRegistrar {
 public:
  // Adds `task` to the registry.
  explicit TaskRegistrar(const TaskRegistration& task);
};

// Registers a task in its own .cc file: DPW_REGISTER_TASK(id, &Schema, obs, act[, rank]).
// The file must be linked as an object (not left in a static library unreferenced).
#define DPW_REGISTER_TASK(id, ...)                            \
  static const ::dpw::TaskRegistrar dpw_task_registrar_##id { \
    ::dpw::TaskRegistration { __VA_ARGS__ }                   \
  }

// Returns the registration of task `name`, or nullptr when there is no such task.
const TaskRegistration* FindTaskRegistration(const std::string& name);
// Returns the schema of task `name`, or nullptr when there is no such task.
const TaskSchema* FindTask(const std::string& name);
// Returns every task's name, sorted.
std::vector<std::string> TaskNames();
// Returns every task in view-column order (TaskRegistration::view_rank, then name).
std::vector<const TaskRegistration*> TasksInViewOrder();

}  // namespace dpw
