#include "common/did_you_mean.h"

#include <algorithm>

#include "common/quote.h"

namespace dpw {

size_t EditDistance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  // Three rows of the dynamic programme: i − 2, i − 1 and i.
  std::vector<size_t> two(m + 1), one(m + 1), cur(m + 1);
  for (size_t j = 0; j <= m; ++j) one[j] = j;
  for (size_t i = 1; i <= n; ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= m; ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      cur[j] = std::min({one[j] + 1, cur[j - 1] + 1, one[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        cur[j] = std::min(cur[j], two[j - 2] + 1);
    }
    std::swap(two, one);
    std::swap(one, cur);
  }
  return one[m];
}

std::string ClosestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  if (word.empty()) return "";
  const size_t limit = word.size() <= 4 ? 1 : 2;
  std::string best;
  size_t best_d = limit + 1;
  std::string prefix_of;
  int prefixes = 0;
  for (const auto& c : candidates) {
    const size_t d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
    if (c.size() > word.size() && c.compare(0, word.size(), word) == 0) {
      ++prefixes;
      prefix_of = c;
    }
  }
  if (!best.empty()) return best;
  return prefixes == 1 ? prefix_of : "";
}

std::string UnknownCommandMessage(
    const std::string& program, const std::string& word,
    const std::vector<std::pair<std::string, std::string>>& commands) {
  std::vector<std::string> names;
  size_t width = 0;
  for (const auto& c : commands) {
    names.push_back(c.first);
    width = std::max(width, c.first.size());
  }
  const std::string near = ClosestMatch(word, names);
  std::string out = "error: unknown command " + Quote(word) +
                    (near.empty() ? "" : " — did you mean '" + near + "'?") + "\ncommands:\n";
  for (const auto& [name, what] : commands)
    out += "  " + name + std::string(width - name.size() + 2, ' ') + what + "\n";
  return out + "run '" + program + " COMMAND --help' for a command's options\n";
}

}  // namespace dpw
