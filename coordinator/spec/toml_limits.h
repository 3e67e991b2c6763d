// Limits on a TOML document checked before it is parsed: its size and its nesting.
#pragma once

#include <cstddef>
#include <string_view>

#include "common/status.h"

namespace dpw {

// Largest sweep spec, in bytes.
inline constexpr size_t kMaxSpecBytes = size_t{1} << 20;
// Deepest nesting of a spec: open arrays and inline tables, plus the dots of a dotted key
// or table header, at any point of the text.
inline constexpr int kMaxSpecNesting = 32;

// Returns ok iff `text` has at most kMaxSpecBytes bytes and nowhere nests deeper than
// kMaxSpecNesting levels, else an InvalidArgument error naming the limit (and the line).
// A single pass over the bytes that knows TOML's strings and comments; it does not parse,
// so that a hostile document never reaches the parser. Thread-safe.
Status CheckTomlLimits(std::string_view text);

}  // namespace dpw
