// Successive halving over episodes (issue 21; Jamieson & Talwalkar 2016, the rungs of
// Hyperband): the rung schedule, the metric at a rung and the decisions of one rung.
// Pure: results in, decisions out — no I/O, no clock.
//
// NOT WIRED YET: the scheduler does not stop jobs at rungs, the store does not keep the
// decisions (docs/adaptive.md).
//
// A rung: the cells are ranked by their metric, highest first, equal metrics by the
// lowest cell index (the earlier cell of the expansion); the top ⌈n/η⌉ (at least one)
// go on to the next rung, the others get no more episodes.
#pragma once

#include <cstdint>
#include <vector>

#include "common/status.h"
#include "coordinator/adaptive/verdict.h"

namespace dpw::adaptive {

// Returns the rungs, ascending: r, r·η, r·η², … while below `episodes`, then `episodes`
// (the jobs' end, where nothing more is decided). Decisions are taken at every rung but
// the last. InvalidArgument (the rules of ValidateRungs) when η <= 1, r < 1, r > episodes
// or r·η > episodes (fewer than two rungs). Integer arithmetic: exact.
StatusOr<std::vector<int64_t>> HalvingRungs(int64_t r, int64_t eta, int64_t episodes);

// Returns a cell's metric at `rung`: the mean over its seeds (in the order given) of the
// mean return over episodes [rung − window, rung) of each seed's curve (episode 0 first).
// InvalidArgument when there is no seed, window outside [1, rung], a curve shorter than
// `rung` or a value in the window that is not finite.
StatusOr<double> RungMetric(const std::vector<std::vector<double>>& returns_by_seed, int64_t rung,
                            int64_t window);

// One cell's metric at a rung.
struct HalvingCell {
  int64_t cell = 0;     // the cell's index in the sweep's expansion
  double metric = 0.0;  // RungMetric of the cell at the rung; higher is better
};

// The decision on one cell at a rung.
struct HalvingCellResult {
  int64_t cell = 0;                      // the cell's index in the sweep's expansion
  double metric = 0.0;                   // as given
  int64_t rank = 0;                      // 1 = best; distinct ranks, equal metrics by cell index
  Verdict verdict = Verdict::kSurvives;  // survives: rank <= keep
};

// The decisions of one rung. Value type.
struct HalvingRungResult {
  int64_t eta = 0;                       // η, the reduction factor
  int64_t keep = 0;                      // ⌈n/η⌉: the cells that go on
  std::vector<HalvingCellResult> cells;  // one per input cell, by ascending cell index
};

// Returns the decisions of a rung over `cells` with reduction factor `eta`. The result
// depends only on the set of cells, not their order. InvalidArgument when there is no
// cell, a cell index twice, a metric that is not finite, or eta <= 1.
StatusOr<HalvingRungResult> HalvingRung(std::vector<HalvingCell> cells, int64_t eta);

}  // namespace dpw::adaptive
