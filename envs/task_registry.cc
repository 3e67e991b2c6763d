#include "envs/task_registry.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace dpw {
namespace {

// Every registered task by name. A function-local static: registrars in other files may
// run before anything else here is initialised.
std::map<std::string, TaskRegistration>& Registry() {
  static std::map<std::string, TaskRegistration> tasks;
  return tasks;
}

}  // namespace

TaskRegistrar::TaskRegistrar(const TaskRegistration& task) {
  const std::string& name = task.schema().name;
  if (!Registry().emplace(name, task).second) {
    std::fprintf(stderr, "fatal: task '%s' registered twice\n", name.c_str());
    std::abort();
  }
}

const TaskRegistration* FindTaskRegistration(const std::string& name) {
  auto it = Registry().find(name);
  return it == Registry().end() ? nullptr : &it->second;
}

const TaskSchema* FindTask(const std::string& name) {
  const TaskRegistration* task = FindTaskRegistration(name);
  return task == nullptr ? nullptr : &task->schema();
}

std::vector<std::string> TaskNames() {
  std::vector<std::string> names;
  for (const auto& [name, task] : Registry()) names.push_back(name);
  return names;
}

std::vector<const TaskRegistration*> TasksInViewOrder() {
  std::vector<const TaskRegistration*> tasks;
  for (const auto& [name, task] : Registry()) tasks.push_back(&task);
  // The map is by name: a stable sort by rank keeps names in order within a rank.
  std::stable_sort(tasks.begin(), tasks.end(),
                   [](const auto* a, const auto* b) { return a->view_rank < b->view_rank; });
  return tasks;
}

}  // namespace dpw
