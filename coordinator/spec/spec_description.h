// The `description` of a sweep spec, read without validating the rest (for listings of
// stored specs: the dashboard, `list`).
#pragma once

#include <string>

namespace dpw {

// Returns the top-level `description` string of the TOML text `spec`, or "" when it has
// none, it is not a string, or the text does not parse (or exceeds the spec limits).
std::string SpecDescription(const std::string& spec);

}  // namespace dpw
