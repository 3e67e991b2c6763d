// The parameters of an adaptive sweep (issue 21) and their validation: racing over seeds
// or successive halving over episodes. Value types; pure.
//
// NOT WIRED YET: nothing reads these from a spec file, the scheduler does not act on
// them and the store does not keep them (docs/adaptive.md says what is missing).
// The keys named in the errors ("adaptive.racing.min_seeds", …) are those the spec's
// [adaptive.racing] / [adaptive.halving] tables are meant to have.
#pragma once

#include <cstdint>
#include <optional>

#include "common/status.h"

namespace dpw::adaptive {

// Racing over seeds: every cell starts with `min_seeds` seeds; after each round of `step`
// more seeds the cells significantly worse than the best (paired t-tests, Holm-corrected,
// level `alpha`) are eliminated, until `max_seeds` seeds or one survivor.
struct RacingSpec {
  int64_t min_seeds = 5;  // seeds of the first round, >= 2
  int64_t step = 5;       // seeds added each round, >= 1
  int64_t max_seeds = 0;  // seeds of the last round, in [min_seeds, the sweep's seeds]
  double alpha = 0.05;    // familywise level of a round's eliminations, in (0, 1)
};

// Successive halving over episodes: rungs at r, r·η, r·η², … below the sweep's episodes
// (then the episodes themselves); at each rung but the last the top ⌈n/η⌉ cells go on.
struct HalvingSpec {
  int64_t min_episodes = 0;  // r, the first rung, >= 1 and r·η <= the sweep's episodes
  int64_t eta = 3;           // η, the reduction factor, an integer > 1
  int64_t window = 1;        // W: the metric is the mean return over the last W episodes
                             // before the rung, 1 <= W <= min_episodes
};

// The adaptive part of a sweep: at most one method; neither is a plain sweep.
struct AdaptiveSpec {
  std::optional<RacingSpec> racing;    // set: race over seeds
  std::optional<HalvingSpec> halving;  // set: successive halving over episodes
};

// What the validation needs of the sweep itself.
struct SweepShape {
  int64_t seeds = 0;     // the number of seeds in the sweep spec (common to all cells)
  int64_t episodes = 0;  // the episodes of every job
};

// Returns ok, or InvalidArgument "adaptive.racing.<key>: <rule> (<values>)" for the first
// broken rule: min_seeds < 2, step < 1, min_seeds > max_seeds, max_seeds > `seeds`,
// alpha outside (0, 1).
Status Validate(const RacingSpec& spec, int64_t seeds);

// Returns ok, or InvalidArgument "adaptive.halving.<key>: <rule> (<values>)" for the first
// broken rule: eta <= 1, min_episodes < 1, a first rung beyond `episodes`, fewer than two
// rungs (min_episodes · eta > episodes), window outside [1, min_episodes].
Status Validate(const HalvingSpec& spec, int64_t episodes);

// Returns ok, or the first error of the methods set (racing first when both are).
Status Validate(const AdaptiveSpec& spec, const SweepShape& shape);

// Returns the rung rules of Validate(HalvingSpec) without the window: ok, or the error
// naming adaptive.halving.eta or adaptive.halving.min_episodes.
Status ValidateRungs(int64_t min_episodes, int64_t eta, int64_t episodes);

}  // namespace dpw::adaptive
