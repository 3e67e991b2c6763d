#include "envs/task_registry.h"

#include "envs/room3d/room3d_config.h"
#include "envs/treasure_hunt/treasure_hunt.h"

namespace dpw {

const TaskSchema* FindTask(const std::string& name) {
  if (name == TreasureHuntSchema().name) return &TreasureHuntSchema();
  if (name == Room3dSchema().name) return &Room3dSchema();
  return nullptr;
}

std::vector<std::string> TaskNames() { return {Room3dSchema().name, TreasureHuntSchema().name}; }

}  // namespace dpw
