#include "worker/job_options.h"

#include <charconv>
#include <set>
#include <vector>

#include "common/learner_params.h"
#include "common/quote.h"
#include "envs/task_registry.h"

namespace dpw {
namespace {

std::string OptionName(const std::string& param) {
  std::string s = "--" + param;
  for (char& c : s)
    if (c == '_') c = '-';
  return s;
}

// Rewrites "name: why" from a parameter check into "--name: why".
std::string AsOptionError(const std::string& msg) {
  const auto colon = msg.find(':');
  if (colon == std::string::npos) return msg;
  const std::string head = msg.substr(0, colon);
  if (head.find(',') != std::string::npos || head.find(' ') != std::string::npos) {
    // Several parameters ("eye_height, wall_height: ..."): name each as an option.
    std::string out;
    size_t start = 0;
    while (start < head.size()) {
      size_t end = head.find(',', start);
      if (end == std::string::npos) end = head.size();
      std::string name = head.substr(start, end - start);
      while (!name.empty() && name.front() == ' ') name.erase(name.begin());
      out += (out.empty() ? "" : ", ") + OptionName(name);
      start = end + 1;
    }
    return out + msg.substr(colon);
  }
  return OptionName(head) + msg.substr(colon);
}

// Returns the value given on the command line in the kind `def` expects.
StatusOr<ParamValue> ParseValue(const ParamDef& def, const std::string& text) {
  if (def.kind == ParamKind::kChoice) return ParamValue(text);
  const char* end = text.data() + text.size();
  if (def.kind == ParamKind::kInt) {
    int64_t v = 0;
    auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec == std::errc() && ptr == end) return ParamValue(v);
  } else {
    double v = 0;
    auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec == std::errc() && ptr == end) return ParamValue(v);
  }
  return Status::InvalidArgument(def.name + ": " + Quote(text) + " is not " +
                                 (def.kind == ParamKind::kInt ? "an integer" : "a number"));
}

StatusOr<int64_t> ParseInt(const std::string& name, const std::string& text) {
  int64_t v = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end)
    return Status::InvalidArgument(name + ": " + Quote(text) + " is not an integer");
  return v;
}

}  // namespace

void JobOptions::AddTo(CLI::App* cmd, int64_t episodes_min, const std::string& episodes_help) {
  episodes_min_ = episodes_min;
  cmd->add_option(
         "--task", task_,
         "task: " +
             [] {
               std::string s;
               for (const auto& n : TaskNames()) s += (s.empty() ? "" : " | ") + n;
               return s;
             }())
      ->required();
  cmd->add_option("--seed", seed_, "job seed (integer >= 0)")->required();
  cmd->add_option("--episodes", episodes_, episodes_help)->required();

  // One option per parameter of any task; each applies only to tasks that define it.
  std::set<std::string> seen;
  auto add_param = [&](const ParamDef& d, const std::string& task) {
    if (!seen.insert(d.name).second) return;
    std::string help = d.help + " [" + ParamValueToDisplayString(d.default_value) + "; " +
                       d.RuleText() + "]" + (task.empty() ? "" : " (" + task + ")");
    if (!d.default_from.empty()) help = d.help + " [" + d.RuleText() + "]";
    cmd->add_option_function<std::string>(
        OptionName(d.name), [this, name = d.name](const std::string& v) { params_[name] = v; },
        help);
  };
  for (const auto& d : LearnerParamDefs()) add_param(d, "");
  for (const auto& d : EvaluationParamDefs()) add_param(d, "");
  for (const auto& name : TaskNames())
    for (const auto& d : FindTask(name)->params) add_param(d, name);
}

StatusOr<Job> JobOptions::Build() const {
  const TaskSchema* task = FindTask(task_);
  if (task == nullptr) {
    std::string known;
    for (const auto& n : TaskNames()) known += (known.empty() ? "" : ", ") + n;
    return Status::InvalidArgument("--task: unknown task " + Quote(task_) + " (known: " + known +
                                   ")");
  }
  const std::vector<ParamDef> defs = JobParamDefs(*task);
  std::map<std::string, const ParamDef*> by_name;
  for (const auto& d : defs) by_name[d.name] = &d;
  std::map<std::string, ParamValue> given;
  for (const auto& [name, text] : params_) {
    auto it = by_name.find(name);
    if (it == by_name.end())
      return Status::InvalidArgument(OptionName(name) + ": does not apply to task " + task_);
    auto v = ParseValue(*it->second, text);
    if (!v.ok()) return Status::InvalidArgument(AsOptionError(v.status().message()));
    given[name] = *v;
  }
  auto seed = ParseInt("--seed", seed_);
  if (!seed.ok()) return seed.status();
  auto episodes = ParseInt("--episodes", episodes_);
  if (!episodes.ok()) return episodes.status();
  if (*episodes < episodes_min_)
    return Status::InvalidArgument("--episodes: must be >= " + std::to_string(episodes_min_));
  const bool none = *episodes == 0;
  auto job = MakeJob(*task, given, *seed, none ? 1 : *episodes);
  if (!job.ok()) return Status::InvalidArgument(AsOptionError(job.status().message()));
  Job out = std::move(job).value();
  if (none) out.episodes = 0;
  return out;
}

}  // namespace dpw
