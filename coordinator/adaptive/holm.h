// Holm's step-down correction of p-values for multiple comparisons. Pure function; not
// wired into anything yet (docs/adaptive.md).
#pragma once

#include <vector>

namespace dpw::adaptive {

// Returns Holm's adjusted p-values of `p`, in the order of `p`: with the m values sorted
// ascending (equal values by position), p̃_(i) = min(1, max_{j<=i} (m − j + 1) · p_(j)).
// Rejecting every hypothesis with p̃ <= α keeps the familywise error rate at α under any
// dependence between the tests (Holm 1979). Equal inputs give equal outputs whatever the
// order of equal values. Requires values in [0, 1].
std::vector<double> HolmAdjust(const std::vector<double>& p);

}  // namespace dpw::adaptive
