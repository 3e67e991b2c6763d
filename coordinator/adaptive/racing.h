// Racing over seeds (issue 21; F-race, Birattari et al. 2002, with paired t-tests as in
// irace's "t-test-holm"): the decisions of one round, given every surviving cell's values
// on the round's seeds. Pure: results in, decisions out — no I/O, no clock.
//
// NOT WIRED YET: the scheduler does not run rounds, the store does not keep them
// (docs/adaptive.md).
//
// A round: the best cell is the one with the highest mean over the seeds (equal means:
// the lowest cell index, i.e. the earlier cell of the expansion). Every other cell c is
// compared with it by a paired t-test of best − c over the shared seeds (two-sided); the
// m = survivors − 1 p-values are Holm-corrected; c is eliminated when its corrected p is
// <= alpha, so that the chance of eliminating any cell as good as the best is at most
// alpha per round. Assumptions: a cell's values on different seeds are independent; the
// paired differences are roughly normal (means over many episodes usually are); the seeds
// are the same for every cell and in the same order (the sweep's seed order).
#pragma once

#include <cstdint>
#include <vector>

#include "common/status.h"
#include "coordinator/adaptive/adaptive_spec.h"
#include "coordinator/adaptive/verdict.h"

namespace dpw::adaptive {

// One surviving cell's values on the round's seeds, in the sweep's seed order.
struct RaceCell {
  int64_t cell = 0;            // the cell's index in the sweep's expansion
  std::vector<double> values;  // the metric of each seed's job; higher is better
};

// The decision on one cell in a round.
struct RaceCellResult {
  int64_t cell = 0;        // the cell's index in the sweep's expansion
  double mean = 0.0;       // mean of the cell's values
  double mean_diff = 0.0;  // mean of best − this cell over the seeds (0 for the best)
  double t = 0.0;          // the paired t of best − this cell (0 for the best)
  double df = 0.0;         // seeds − 1
  double p_raw = 1.0;      // two-sided p-value of the paired test (1 for the best)
  double p_holm = 1.0;     // p_raw Holm-corrected over the round's comparisons
  Verdict verdict = Verdict::kSurvives;  // eliminated: p_holm <= alpha and worse
};

// The decisions of one round. Value type.
struct RaceRoundResult {
  int64_t seeds = 0;                  // the seeds per cell in the round
  int64_t best_cell = 0;              // the cell every other was compared with
  int64_t comparisons = 0;            // m, the number of tests Holm corrects for
  int64_t survivors = 0;              // cells with Verdict::kSurvives (>= 1: the best survives)
  double alpha = 0.0;                 // the level the round used
  std::vector<RaceCellResult> cells;  // one per input cell, by ascending cell index
};

// Returns the decisions of a round over `cells` at level `alpha`. The result depends only
// on the set of cells, not their order. InvalidArgument when there is no cell, a cell
// index twice, fewer than 2 seeds, cells with different numbers of values (the matrix
// must be complete), a value that is not finite, or alpha outside (0, 1).
StatusOr<RaceRoundResult> RaceRound(std::vector<RaceCell> cells, double alpha);

// Returns the seeds per cell of each round: min_seeds, min_seeds + step, … and max_seeds
// last (the last step may be shorter). Requires a valid spec.
std::vector<int64_t> RacingRounds(const RacingSpec& spec);

// Returns true when the race ends after `round`: one survivor or max_seeds reached.
bool RaceIsOver(const RacingSpec& spec, const RaceRoundResult& round);

}  // namespace dpw::adaptive
