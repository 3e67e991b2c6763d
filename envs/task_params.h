// A task's parameters written once: each definition (name, rule, help) is bound to the
// field of the task's config struct it fills, so the schema's ParamDefs and the config's
// FromParamSet come from one list. Defaults are the config struct's own initialisers.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/param.h"

namespace dpw {

// The parameter list of config type `Config` (default-constructible). Build it once
// (a function-local static), then read defs() for the schema and Read() for configs.
template <class Config>
class TaskParams {
 public:
  // Adds a real parameter read into `field`, range [lo, hi] (open ends as flagged).
  TaskParams& Real(const char* name, double Config::*field, double lo, bool lo_open, double hi,
                   bool hi_open, const char* help) {
    defs_.push_back(RealParam(name, Config{}.*field, lo, lo_open, hi, hi_open, help));
    readers_.push_back(
        [n = std::string(name), field](const ParamSet& s, Config* c) { c->*field = s.Real(n); });
    return *this;
  }
  // Adds an integer parameter read into `field`, range [lo, hi].
  TaskParams& Int(const char* name, int64_t Config::*field, int64_t lo, int64_t hi,
                  const char* help) {
    defs_.push_back(IntParam(name, Config{}.*field, lo, hi, help));
    readers_.push_back(
        [n = std::string(name), field](const ParamSet& s, Config* c) { c->*field = s.Int(n); });
    return *this;
  }
  // Adds a choice parameter (default `def`) that `apply` turns into config fields.
  TaskParams& Choice(const char* name, const char* def, std::vector<std::string> choices,
                     void (*apply)(const std::string& value, Config* c), const char* help) {
    defs_.push_back(ChoiceParam(name, def, std::move(choices), help));
    readers_.push_back(
        [n = std::string(name), apply](const ParamSet& s, Config* c) { apply(s.Str(n), c); });
    return *this;
  }

  // Returns the definitions, in the order added.
  const std::vector<ParamDef>& defs() const { return defs_; }
  // Returns the config read from a complete parameter set holding every parameter here.
  Config Read(const ParamSet& set) const {
    Config c;
    for (const auto& read : readers_) read(set, &c);
    return c;
  }

 private:
  std::vector<ParamDef> defs_;
  std::vector<std::function<void(const ParamSet&, Config*)>> readers_;
};

}  // namespace dpw
