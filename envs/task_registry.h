// The tasks this build knows, by name.
#pragma once

#include <string>
#include <vector>

#include "common/job.h"

namespace dpw {

// Returns the schema of task `name`, or nullptr when there is no such task.
const TaskSchema* FindTask(const std::string& name);
// Returns every task's name, sorted.
std::vector<std::string> TaskNames();

}  // namespace dpw
