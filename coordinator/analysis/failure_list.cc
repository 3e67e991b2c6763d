#include "coordinator/analysis/failure_list.h"

#include <algorithm>

#include "common/quote.h"

namespace dpw {

std::string FailureLine(const FailedJob& job, const std::vector<std::string>& key_order) {
  std::string s;
  const auto add = [&](const std::string& key, const ParamValue& v) {
    s += (s.empty() ? "" : " ") + key + "=" + ParamValueToDisplayString(v);
  };
  for (const auto& key : key_order) {
    auto it = job.cell.find(key);
    if (it != job.cell.end()) add(key, it->second);
  }
  for (const auto& [key, value] : job.cell)
    if (std::find(key_order.begin(), key_order.end(), key) == key_order.end()) add(key, value);
  s += (s.empty() ? "seed=" : " seed=") + std::to_string(job.seed);
  s += ": " + (job.error.empty() ? std::string("(no error recorded)") : Escape(job.error, 400));
  s += " (job " + job.id.substr(0, 8) + "…, " + std::to_string(job.attempts) +
       (job.attempts == 1 ? " attempt)" : " attempts)");
  return s;
}

Status WriteFailures(ResultsReader& store, const std::string& sweep,
                     const std::vector<std::string>& key_order, int64_t limit, std::FILE* out,
                     int64_t* count) {
  int64_t total = 0;
  auto jobs = store.FailedJobs(sweep, limit, &total);
  if (!jobs.ok()) return jobs.status();
  if (count) *count = total;
  if (total == 0) return Status::Ok();
  std::string text = std::to_string(total) + " job(s) failed:\n";
  for (const auto& j : *jobs) text += "  " + FailureLine(j, key_order) + "\n";
  if (total > static_cast<int64_t>(jobs->size()))
    text += "  … and " + std::to_string(total - static_cast<int64_t>(jobs->size())) + " more\n";
  if (std::fputs(text.c_str(), out) < 0) return Status::IoError("writing the failed jobs");
  return Status::Ok();
}

}  // namespace dpw
