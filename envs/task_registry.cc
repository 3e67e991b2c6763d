#include "envs/task_registry.h"

#include "envs/treasure_hunt/treasure_hunt.h"

namespace dpw {

const TaskSchema* FindTask(const std::string& name) {
  if (name == TreasureHuntSchema().name) return &TreasureHuntSchema();
  return nullptr;
}

std::vector<std::string> TaskNames() { return {TreasureHuntSchema().name}; }

}  // namespace dpw
