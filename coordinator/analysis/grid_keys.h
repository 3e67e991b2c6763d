// The grid keys of a sweep's cells, outermost first, recovered from the cells alone.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/param.h"

namespace dpw {

// Returns the keys of `cells` (given in membership order, i.e. row-major order of the
// spec's grid) other than those in `except`, outermost first: a key's value changes
// from one cell to the next the less often the further out it is (ties by name).
std::vector<std::string> OuterToInnerKeys(
    const std::vector<const std::map<std::string, ParamValue>*>& cells,
    const std::vector<std::string>& except);

}  // namespace dpw
