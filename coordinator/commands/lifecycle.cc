#include "coordinator/commands/lifecycle.h"

#include "common/quote.h"
#include "coordinator/analysis/status_report.h"

namespace dpw::cli {

std::string ShownState(const SweepRecord& rec) {
  if (rec.state == "running" && !RunningNow(rec)) return "not running";
  return rec.state;
}

std::string TagProblem(const std::string& tag) {
  if (tag.empty()) return "a tag cannot be empty";
  if (tag.size() > 64) return "tag " + Quote(tag) + " is longer than 64 bytes";
  for (const unsigned char c : tag)
    if (c <= ' ' || c == 0x7f || c == ',')
      return "tag " + Quote(tag) + " has a space, comma or control character";
  return "";
}

std::string ShortTime(const std::string& iso) {
  if (iso.size() < 16 || iso[10] != 'T') return iso;
  return iso.substr(0, 10) + " " + iso.substr(11, 5);
}

std::string JoinTags(const std::vector<std::string>& tags, const std::string& sep) {
  std::string out;
  for (const auto& t : tags) out += (out.empty() ? "" : sep) + t;
  return out;
}

}  // namespace dpw::cli
