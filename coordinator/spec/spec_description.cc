#include "coordinator/spec/spec_description.h"

#include <toml++/toml.h>

#include "coordinator/spec/toml_limits.h"

namespace dpw {

std::string SpecDescription(const std::string& spec) {
  if (!CheckTomlLimits(spec).ok()) return "";
  try {
    const toml::table t = toml::parse(spec);
    if (const auto* d = t.get_as<std::string>("description")) return d->get();
  } catch (const std::exception&) {
  }
  return "";
}

}  // namespace dpw
