// The keys of a selection of sweeps: which parameters vary (the grid and sampled keys, and
// `sweep` across several sweeps), in what order reports show them, and how a key's values
// are ordered and named.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "common/param.h"

namespace dpw {

// What the command layer knows of the selected sweeps' specs and tasks (the analysis
// library links no envs). Every member may be empty: reports then fall back on the data
// (keys by name, varied keys outermost first). Value type.
struct SweepKeys {
  std::vector<std::string> params;   // every parameter of the sweeps' tasks, schema order
  std::vector<std::string> spec;     // the specs' [grid] then [sample] keys, in file order
  std::vector<std::string> sampled;  // the [sample] keys
};

// The pseudo-key naming an item's sweep.
inline constexpr const char* kSweepKey = "sweep";

// Returns the keys of `cells` (given in membership order, i.e. row-major order of the
// spec's grid) other than those in `except`, outermost first: a key's value changes
// from one cell to the next the less often the further out it is (ties by name).
std::vector<std::string> OuterToInnerKeys(
    const std::vector<const std::map<std::string, ParamValue>*>& cells,
    const std::vector<std::string>& except);

// Returns `params` with `sweep` added under kSweepKey.
std::map<std::string, ParamValue> WithSweep(const std::map<std::string, ParamValue>& params,
                                            const std::string& sweep);

// Returns the keys that vary among `items` (each job's or cell's parameters, with kSweepKey
// across several sweeps): those whose value is not the same in every item (a key missing
// from some counts as varying) and that are keys of `cells` (the items' grid and sampled
// values, in step with `items`) or kSweepKey, or else constant within each sweep (a fixed
// value that differs between sweeps) or not determined by those keys within a sweep
// (lambda_action, following lambda, is not a key).
// Without `cells` every key whose value is not the same counts. Ordered: kSweepKey first,
// then the keys of `order` in that order, then the rest outermost first (OuterToInnerKeys).
std::vector<std::string> VariedKeys(
    const std::vector<const std::map<std::string, ParamValue>*>& items,
    const std::vector<const std::map<std::string, ParamValue>*>& cells,
    const std::vector<std::string>& order);

// Returns `order`, then every other key of `items` by name.
std::vector<std::string> AllKeys(const std::vector<const std::map<std::string, ParamValue>*>& items,
                                 const std::vector<std::string>& order);

// Returns the distinct values of `key` among `items` (those that have it): numbers
// ascending, text in order of first appearance.
std::vector<ParamValue> KeyLevels(
    const std::vector<const std::map<std::string, ParamValue>*>& items, const std::string& key);

// Returns `key` as reports name it: "λ" for lambda, the key itself otherwise.
std::string KeyLabel(const std::string& key);

// Returns "a, b and c" of `names` ("" when empty).
std::string JoinNames(const std::vector<std::string>& names);

// Returns "sweep NAME" or "sweeps A, B" (for messages and headings).
std::string SweepsText(const std::vector<std::string>& sweeps);

}  // namespace dpw
