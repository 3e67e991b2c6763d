#include "coordinator/analysis/grid_keys.h"

#include <algorithm>
#include <set>
#include <utility>

namespace dpw {
namespace {

bool IsNumber(const ParamValue& v) { return !std::holds_alternative<std::string>(v); }

double AsDouble(const ParamValue& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

}  // namespace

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

std::map<std::string, ParamValue> WithSweep(const std::map<std::string, ParamValue>& params,
                                            const std::string& sweep) {
  std::map<std::string, ParamValue> m = params;
  m[kSweepKey] = sweep;
  return m;
}

std::vector<std::string> VariedKeys(
    const std::vector<const std::map<std::string, ParamValue>*>& items,
    const std::vector<const std::map<std::string, ParamValue>*>& cells,
    const std::vector<std::string>& order) {
  std::set<std::string> varied;
  if (!items.empty()) {
    std::set<std::string> keys;
    for (const auto* m : items)
      for (const auto& [k, v] : *m) keys.insert(k);
    for (const auto& k : keys) {
      const auto first = items[0]->find(k);
      for (const auto* m : items) {
        const auto it = m->find(k);
        if (it == m->end() || first == items[0]->end() || !(it->second == first->second)) {
          varied.insert(k);
          break;
        }
      }
    }
  }
  if (!cells.empty() && cells.size() == items.size()) {
    // The base keys: the grid and sampled keys (and the sweep) that vary.
    std::set<std::string> base;
    for (const auto* c : cells)
      for (const auto& [k, v] : *c)
        if (varied.count(k)) base.insert(k);
    if (varied.count(kSweepKey)) base.insert(kSweepKey);
    auto text = [](const std::map<std::string, ParamValue>& m, const std::string& k) {
      auto it = m.find(k);
      if (it == m.end()) return std::string("\x01");
      return std::string(std::holds_alternative<std::string>(it->second) ? "s" : "n") +
             ParamValueToString(it->second);
    };
    std::set<std::string> kept = base;
    base.erase(kSweepKey);
    for (const auto& k : varied) {
      if (kept.count(k)) continue;
      // Per sweep: the value of `k` by the base values. Kept when it is constant within
      // each sweep (a fixed value that differs between them) or not determined by the
      // base values within one; dropped when it follows them (a default taken from a key).
      std::map<std::string, std::map<std::vector<std::string>, std::string>> by_sweep;
      std::map<std::string, std::set<std::string>> values;
      bool undetermined = false;
      for (const auto* m : items) {
        const std::string sweep = text(*m, kSweepKey);
        std::vector<std::string> key;
        for (const auto& b : base) key.push_back(text(*m, b));
        const std::string v = text(*m, k);
        values[sweep].insert(v);
        auto [it, fresh] = by_sweep[sweep].emplace(std::move(key), v);
        undetermined |= !fresh && it->second != v;
      }
      const bool constant = std::all_of(values.begin(), values.end(),
                                        [](const auto& sv) { return sv.second.size() == 1; });
      if (constant || undetermined) kept.insert(k);
    }
    varied = kept;
  }
  std::vector<std::string> out;
  auto take = [&](const std::string& k) {
    if (varied.count(k) && std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  };
  take(kSweepKey);
  for (const auto& k : order) take(k);
  if (out.size() < varied.size()) {
    std::vector<std::string> except = out;
    std::vector<std::map<std::string, ParamValue>> rest;
    rest.reserve(items.size());
    for (const auto* m : items) {
      std::map<std::string, ParamValue> r;
      for (const auto& [k, v] : *m)
        if (varied.count(k)) r.emplace(k, v);
      rest.push_back(std::move(r));
    }
    std::vector<const std::map<std::string, ParamValue>*> ptrs;
    for (const auto& r : rest) ptrs.push_back(&r);
    for (const auto& k : OuterToInnerKeys(ptrs, except)) take(k);
  }
  return out;
}

std::vector<std::string> AllKeys(const std::vector<const std::map<std::string, ParamValue>*>& items,
                                 const std::vector<std::string>& order) {
  std::vector<std::string> out = order;
  std::set<std::string> seen(order.begin(), order.end());
  std::set<std::string> rest;
  for (const auto* m : items)
    for (const auto& [k, v] : *m)
      if (!seen.count(k)) rest.insert(k);
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

std::vector<ParamValue> KeyLevels(
    const std::vector<const std::map<std::string, ParamValue>*>& items, const std::string& key) {
  std::vector<ParamValue> levels;
  for (const auto* m : items) {
    auto it = m->find(key);
    if (it == m->end()) continue;
    if (std::find(levels.begin(), levels.end(), it->second) == levels.end())
      levels.push_back(it->second);
  }
  const bool numbers = std::all_of(levels.begin(), levels.end(), IsNumber);
  if (numbers)
    std::stable_sort(levels.begin(), levels.end(), [](const ParamValue& a, const ParamValue& b) {
      return AsDouble(a) < AsDouble(b);
    });
  return levels;
}

std::string KeyLabel(const std::string& key) { return key == "lambda" ? "λ" : key; }

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) s += i + 1 == names.size() ? " and " : ", ";
    s += names[i];
  }
  return s;
}

std::string SweepsText(const std::vector<std::string>& sweeps) {
  if (sweeps.size() == 1) return "sweep " + sweeps[0];
  std::string s = "sweeps ";
  for (size_t i = 0; i < sweeps.size(); ++i) s += (i ? ", " : "") + sweeps[i];
  return s;
}

}  // namespace dpw
