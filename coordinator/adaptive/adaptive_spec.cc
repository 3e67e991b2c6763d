#include "coordinator/adaptive/adaptive_spec.h"

#include <cmath>
#include <string>

#include "fmt/format.h"

namespace dpw::adaptive {
namespace {

// Returns InvalidArgument "<key>: <rule>".
Status KeyError(const char* key, const std::string& rule) {
  return Status::InvalidArgument(std::string(key) + ": " + rule);
}

}  // namespace

Status Validate(const RacingSpec& spec, int64_t seeds) {
  if (spec.min_seeds < 2) {
    return KeyError("adaptive.racing.min_seeds",
                    fmt::format("must be at least 2, a paired test needs two seeds per cell "
                                "(min_seeds = {})",
                                spec.min_seeds));
  }
  if (spec.step < 1) {
    return KeyError("adaptive.racing.step",
                    fmt::format("must be at least 1 (step = {})", spec.step));
  }
  if (spec.min_seeds > spec.max_seeds) {
    return KeyError("adaptive.racing.min_seeds",
                    fmt::format("must not exceed max_seeds (min_seeds = {} > max_seeds = {})",
                                spec.min_seeds, spec.max_seeds));
  }
  if (spec.max_seeds > seeds) {
    return KeyError("adaptive.racing.max_seeds",
                    fmt::format("must not exceed the sweep's seeds (max_seeds = {} > seeds = {})",
                                spec.max_seeds, seeds));
  }
  if (!(spec.alpha > 0.0 && spec.alpha < 1.0)) {
    return KeyError("adaptive.racing.alpha",
                    fmt::format("must be in (0, 1) (alpha = {})", spec.alpha));
  }
  return Status::Ok();
}

Status ValidateRungs(int64_t min_episodes, int64_t eta, int64_t episodes) {
  if (eta <= 1) {
    return KeyError("adaptive.halving.eta", fmt::format("must be greater than 1 (eta = {})", eta));
  }
  if (min_episodes < 1) {
    return KeyError("adaptive.halving.min_episodes",
                    fmt::format("must be at least 1 (min_episodes = {})", min_episodes));
  }
  if (min_episodes > episodes) {
    return KeyError("adaptive.halving.min_episodes",
                    fmt::format("the first rung is beyond episodes (min_episodes = {} > "
                                "episodes = {})",
                                min_episodes, episodes));
  }
  if (min_episodes > episodes / eta) {  // min_episodes · eta > episodes, without overflow
    return KeyError("adaptive.halving.min_episodes",
                    fmt::format("halving needs two rungs, min_episodes · eta <= episodes "
                                "({} · {} > episodes = {})",
                                min_episodes, eta, episodes));
  }
  return Status::Ok();
}

Status Validate(const HalvingSpec& spec, int64_t episodes) {
  Status rungs = ValidateRungs(spec.min_episodes, spec.eta, episodes);
  if (!rungs.ok()) return rungs;
  if (spec.window < 1 || spec.window > spec.min_episodes) {
    return KeyError("adaptive.halving.window",
                    fmt::format("must be in [1, min_episodes] (window = {}, min_episodes = {})",
                                spec.window, spec.min_episodes));
  }
  return Status::Ok();
}

Status Validate(const AdaptiveSpec& spec, const SweepShape& shape) {
  // Either method alone or both together (issue 21): each is checked on its own.
  if (spec.racing) {
    if (Status st = Validate(*spec.racing, shape.seeds); !st.ok()) return st;
  }
  if (spec.halving) return Validate(*spec.halving, shape.episodes);
  return Status::Ok();
}

}  // namespace dpw::adaptive
