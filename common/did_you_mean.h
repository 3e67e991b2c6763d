// "Did you mean …?" for misspelt command names: an edit distance and the closest of a
// list of candidates.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace dpw {

// Returns the optimal-string-alignment distance between `a` and `b`: the fewest
// insertions, deletions, substitutions and swaps of two adjacent characters that turn
// one into the other (bytes, case-sensitive).
size_t EditDistance(const std::string& a, const std::string& b);

// Returns the candidate closest to `word` if it is close enough to be a likely typo
// (distance ≤ 1 for words of up to 4 characters, ≤ 2 otherwise; or `word` is a prefix
// of exactly one candidate), the first of equally close ones; "" when none is.
std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates);

// Returns the lines `program` prints for the unknown command `word`: "error: unknown
// command 'result' — did you mean 'results'?" (no question without a close match), then
// every command of `commands` (name, one-line description) and where help is.
std::string UnknownCommandMessage(const std::string& program, const std::string& word,
                                  const std::vector<std::pair<std::string, std::string>>& commands);

}  // namespace dpw
