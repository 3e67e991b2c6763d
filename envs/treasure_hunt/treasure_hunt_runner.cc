// Treasure Hunt's worker-side registration (worker/job/task_runner.h): RunJobOn
// instantiated for TreasureHunt. Linked into dpw-worker only (not the coordinator).
#include "envs/treasure_hunt/treasure_hunt.h"
#include "worker/job/task_runner.h"

DPW_REGISTER_TASK_RUNNER(treasure_hunt, &::dpw::TreasureHuntSchema, ::dpw::TreasureHunt,
                         ::dpw::TreasureHuntConfig);
