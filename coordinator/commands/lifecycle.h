// What the lifecycle commands (list, show, delete, note, tag) share: a sweep's state as
// shown, tag rules, short times.
#pragma once

#include <string>
#include <vector>

#include "coordinator/store/results_reader.h"

namespace dpw::cli {

// Returns `rec.state`, or "not running" for a "running" sweep whose coordinator is gone
// (status_report.h's rule).
std::string ShownState(const SweepRecord& rec);

// Returns "" when `tag` may be a tag (1 to 64 bytes, none of them whitespace, a control
// character or a comma), else why not.
std::string TagProblem(const std::string& tag);

// Returns an ISO-8601 time "2026-12-15T09:14:06.123Z" as "2026-12-15 09:14".
std::string ShortTime(const std::string& iso);

// Returns `tags` joined with `sep`.
std::string JoinTags(const std::vector<std::string>& tags, const std::string& sep);

}  // namespace dpw::cli
