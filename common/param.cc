#include "common/param.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/quote.h"

namespace dpw {
namespace {

// "%.17g": to_chars with a precision is printf's conversion, several times faster.
std::string FormatReal(double v) {
  char buf[40];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  if (ec == std::errc()) return std::string(buf, end);
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string FormatBound(double v) {
  if (v <= -1e308) return "-inf";
  if (v >= 1e308) return "inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string ParamValueToString(const ParamValue& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return FormatReal(*d);
  return std::get<std::string>(v);
}

std::string ParamValueToDisplayString(const ParamValue& v) {
  const auto* d = std::get_if<double>(&v);
  if (d == nullptr) return ParamValueToString(v);
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, *d);
  return ec == std::errc() ? std::string(buf, end) : FormatReal(*d);
}

std::string ParamDef::RuleText() const {
  if (kind == ParamKind::kChoice) {
    std::string s = "one of ";
    for (size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s;
  }
  std::string s = kind == ParamKind::kInt ? "an integer" : "a number";
  if (lo <= -1e308 && hi >= 1e308) return s;
  if (hi >= 1e308) return s + (lo_open ? " > " : " >= ") + FormatBound(lo);
  if (lo <= -1e308) return s + (hi_open ? " < " : " <= ") + FormatBound(hi);
  return s + " in " + (lo_open ? "(" : "[") + FormatBound(lo) + ", " + FormatBound(hi) +
         (hi_open ? ")" : "]");
}

StatusOr<ParamValue> ParamDef::Check(const ParamValue& v) const {
  auto bad = [&](const std::string& why) {
    return Status::InvalidArgument(name + ": " + why + " (must be " + RuleText() + ")");
  };
  if (kind == ParamKind::kChoice) {
    const auto* s = std::get_if<std::string>(&v);
    if (!s) return bad("expected a string, got " + ParamValueToDisplayString(v));
    for (const auto& c : choices)
      if (c == *s) return ParamValue(*s);
    return bad("unknown value " + Quote(*s));
  }
  double x;
  if (const auto* i = std::get_if<int64_t>(&v)) {
    x = static_cast<double>(*i);
  } else if (const auto* d = std::get_if<double>(&v)) {
    if (kind == ParamKind::kInt) {
      if (std::floor(*d) != *d || !std::isfinite(*d))
        return bad("expected an integer, got " + ParamValueToString(v));
    }
    x = *d;
  } else {
    return bad("expected a number, got " + Quote(std::get<std::string>(v)));
  }
  if (!std::isfinite(x)) return bad("not a finite number");
  const bool below = lo_open ? !(x > lo) : !(x >= lo);
  const bool above = hi_open ? !(x < hi) : !(x <= hi);
  if (below || above) return bad("value " + ParamValueToString(v) + " is out of range");
  if (kind == ParamKind::kInt) return ParamValue(static_cast<int64_t>(x));
  return ParamValue(x);
}

ParamDef RealParam(std::string name, double def, double lo, bool lo_open, double hi, bool hi_open,
                   std::string help) {
  ParamDef d;
  d.name = std::move(name);
  d.kind = ParamKind::kReal;
  d.default_value = def;
  d.lo = lo;
  d.hi = hi;
  d.lo_open = lo_open;
  d.hi_open = hi_open;
  d.help = std::move(help);
  return d;
}

ParamDef IntParam(std::string name, int64_t def, int64_t lo, int64_t hi, std::string help) {
  ParamDef d;
  d.name = std::move(name);
  d.kind = ParamKind::kInt;
  d.default_value = def;
  d.lo = static_cast<double>(lo);
  d.hi = static_cast<double>(hi);
  d.help = std::move(help);
  return d;
}

ParamDef ChoiceParam(std::string name, std::string def, std::vector<std::string> choices,
                     std::string help) {
  ParamDef d;
  d.name = std::move(name);
  d.kind = ParamKind::kChoice;
  d.default_value = std::move(def);
  d.choices = std::move(choices);
  d.help = std::move(help);
  return d;
}

StatusOr<ParamSet> ParamSet::Build(const std::vector<ParamDef>& defs,
                                   const std::map<std::string, ParamValue>& given) {
  std::map<std::string, const ParamDef*> by_name;
  for (const auto& d : defs) by_name[d.name] = &d;
  for (const auto& [name, value] : given) {
    if (!by_name.count(name)) return Status::InvalidArgument(KeyText(name) + ": unknown parameter");
  }
  ParamSet set;
  // Plain defaults and given values first, derived defaults after.
  for (const auto& d : defs) {
    auto it = given.find(d.name);
    if (it == given.end() && !d.default_from.empty()) continue;
    auto checked = d.Check(it == given.end() ? d.default_value : it->second);
    if (!checked.ok()) return checked.status();
    set.values_[d.name] = *checked;
  }
  for (const auto& d : defs) {
    if (set.values_.count(d.name)) continue;
    auto src = set.values_.find(d.default_from);
    if (src == set.values_.end())
      return Status::Internal(d.name + ": default source '" + d.default_from + "' undefined");
    auto checked = d.Check(src->second);
    if (!checked.ok()) return checked.status();
    set.values_[d.name] = *checked;
  }
  return set;
}

double ParamSet::Real(const std::string& name) const {
  const ParamValue& v = values_.at(name);
  if (const auto* i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

int64_t ParamSet::Int(const std::string& name) const { return std::get<int64_t>(values_.at(name)); }

const std::string& ParamSet::Str(const std::string& name) const {
  return std::get<std::string>(values_.at(name));
}

}  // namespace dpw
