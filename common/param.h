// Named parameters: definitions with defaults and validation rules, and complete sets.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "common/status.h"

namespace dpw {

// One parameter value: an integer, a real or a string.
using ParamValue = std::variant<int64_t, double, std::string>;

// Returns `v` as text: integers in decimal, reals with 17 significant digits (round-trip),
// strings as they are.
std::string ParamValueToString(const ParamValue& v);
// Returns `v` as text for people: as ParamValueToString, but reals in the shortest form that
// reads back as the same double (0.15, not 0.14999999999999999). Not for job ids.
std::string ParamValueToDisplayString(const ParamValue& v);

// The type of a parameter.
enum class ParamKind { kInt, kReal, kChoice };

// The definition of one parameter: its name (snake_case, as in specs and DB columns),
// kind, default, allowed range or choices, and help. Value type.
struct ParamDef {
  std::string name;
  ParamKind kind = ParamKind::kReal;
  ParamValue default_value;
  // When non-empty, the default is the value of this other parameter (λ' defaults to λ).
  std::string default_from;
  // Numeric range: lo <= v <= hi, open ends excluded. Infinite bounds mean unbounded.
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  // Allowed values of a kChoice parameter.
  std::vector<std::string> choices;
  std::string help;

  // Returns `v` converted to this parameter's kind (an integer is accepted for a real)
  // if it satisfies the rule, else an error naming the parameter and the rule.
  StatusOr<ParamValue> Check(const ParamValue& v) const;
  // Returns the rule as text, e.g. "in [0, 1)" or "one of plain, noise".
  std::string RuleText() const;
};

// Returns a real parameter definition with range [lo, hi] (open ends as flagged).
ParamDef RealParam(std::string name, double def, double lo, bool lo_open, double hi, bool hi_open,
                   std::string help);
// Returns an integer parameter definition with range [lo, hi].
ParamDef IntParam(std::string name, int64_t def, int64_t lo, int64_t hi, std::string help);
// Returns a choice parameter definition.
ParamDef ChoiceParam(std::string name, std::string def, std::vector<std::string> choices,
                     std::string help);

// A complete, validated parameter set: every defined parameter has a value. Ordered by
// name, which makes its iteration order canonical. Value type; thread-compatible.
class ParamSet {
 public:
  // Returns the set built from `defs`, overridden by `given` (name → value); an error
  // naming the key for an unknown name or a value that breaks its rule.
  static StatusOr<ParamSet> Build(const std::vector<ParamDef>& defs,
                                  const std::map<std::string, ParamValue>& given);

  // Returns the real value of `name` (an integer value converted); requires presence.
  double Real(const std::string& name) const;
  // Returns the integer value of `name`; requires presence and integer kind.
  int64_t Int(const std::string& name) const;
  // Returns the string value of `name`; requires presence and string kind.
  const std::string& Str(const std::string& name) const;
  // Returns true iff `name` has a value.
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  // Returns every (name, value), ordered by name.
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  std::map<std::string, ParamValue> values_;
};

}  // namespace dpw
