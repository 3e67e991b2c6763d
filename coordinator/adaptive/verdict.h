// The verdict of an adaptive decision on one cell. Not wired into anything yet
// (docs/adaptive.md).
#pragma once

namespace dpw::adaptive {

// What a round (racing) or rung (halving) decides for one cell.
enum class Verdict {
  kSurvives,    // racing: gets the next round; halving: goes on to the next rung
  kEliminated,  // gets no more seeds (racing) or episodes (halving)
};

// Returns "survives" or "eliminated": the text the store is meant to keep.
const char* VerdictName(Verdict verdict);

}  // namespace dpw::adaptive
