#include "coordinator/analysis/grid_keys.h"

#include <algorithm>
#include <set>
#include <utility>

namespace dpw {

std::vector<std::string> OuterToInnerKeys(
    const std::vector<const std::map<std::string, ParamValue>*>& cells,
    const std::vector<std::string>& except) {
  std::set<std::string> keys;
  for (const auto* c : cells)
    for (const auto& [k, v] : *c)
      if (std::find(except.begin(), except.end(), k) == except.end()) keys.insert(k);
  std::vector<std::pair<size_t, std::string>> changes;
  for (const auto& k : keys) {
    size_t n = 0;
    for (size_t i = 1; i < cells.size(); ++i) {
      auto a = cells[i - 1]->find(k), b = cells[i]->find(k);
      const bool a_has = a != cells[i - 1]->end(), b_has = b != cells[i]->end();
      n += a_has == b_has && (!a_has || a->second == b->second) ? 0 : 1;
    }
    changes.emplace_back(n, k);
  }
  std::stable_sort(changes.begin(), changes.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (auto& [n, k] : changes) out.push_back(std::move(k));
  return out;
}

}  // namespace dpw
