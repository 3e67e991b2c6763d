// What an episode loop holds between two episodes, as plain data (checkpoints).
#pragma once

#include <cstdint>
#include <vector>

#include "common/rng.h"
#include "worker/learner/learner_state.h"

namespace dpw {

// The learner, the env's carried state and the loop's three other random streams at an
// episode boundary. Value type.
struct EpisodeLoopState {
  LearnerState learner;      // includes the learner stream
  RngState dynamics;         // env transition noise during learning episodes
  RngState placement;        // env start placements during learning episodes
  RngState evaluation;       // everything random in evaluation episodes
  std::vector<uint8_t> env;  // what the env's SaveBoundaryState wrote
};

}  // namespace dpw
