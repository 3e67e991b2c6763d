// The record of one adaptive decision on one cell, as the store is meant to keep it (one
// row per cell per round or rung), with the reason in words. Value type; pure.
//
// NOT WIRED YET: no table holds these; the scheduler does not make them
// (docs/adaptive.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coordinator/adaptive/halving.h"
#include "coordinator/adaptive/racing.h"
#include "coordinator/adaptive/verdict.h"

namespace dpw::adaptive {

// Which method took a decision.
enum class Method { kRacing, kHalving };

// One decision on one cell.
struct DecisionRecord {
  Method method = Method::kRacing;
  int64_t stage = 0;       // the round (racing) or rung (halving), 0 first
  int64_t budget = 0;      // seeds per cell in the round, or episodes at the rung
  int64_t cell = 0;        // the cell's index in the sweep's expansion
  double statistic = 0.0;  // racing: paired t of best − cell (0 for the best);
                           // halving: the cell's metric at the rung
  double p = 1.0;          // racing: the Holm-corrected p-value; halving: 1
  int64_t rank = 0;        // halving: 1 = best; racing: 0
  Verdict verdict = Verdict::kSurvives;
  std::string reason;  // one line, e.g. "eliminated: worse than cell 3 …"
};

// Returns "racing" or "halving": the text the store is meant to keep.
const char* MethodName(Method method);

// Returns one record per cell of `round`, by ascending cell index; `stage` is the
// round's number (0 first).
std::vector<DecisionRecord> RaceDecisions(const RaceRoundResult& round, int64_t stage);

// Returns one record per cell of `rung`, by ascending cell index; `stage` is the rung's
// number (0 first) and `episodes` the rung itself.
std::vector<DecisionRecord> HalvingDecisions(const HalvingRungResult& rung, int64_t stage,
                                             int64_t episodes);

}  // namespace dpw::adaptive
