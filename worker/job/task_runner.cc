#include "worker/job/task_runner.h"

#include <cstdio>
#include <cstdlib>
#include <map>

namespace dpw {
namespace {

// Every registered runner by task name (function-local: registrars run at static
// initialisation, in any order).
std::map<std::string, TaskRunner>& Runners() {
  static std::map<std::string, TaskRunner> runners;
  return runners;
}

}  // namespace

TaskRunnerRegistrar::TaskRunnerRegistrar(const TaskSchema& (*schema)(), const TaskRunner& runner) {
  const std::string& name = schema().name;
  if (!Runners().emplace(name, runner).second) {
    std::fprintf(stderr, "fatal: a second runner of task '%s'\n", name.c_str());
    std::abort();
  }
}

const TaskRunner* FindTaskRunner(const std::string& name) {
  auto it = Runners().find(name);
  return it == Runners().end() ? nullptr : &it->second;
}

}  // namespace dpw
