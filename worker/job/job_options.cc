#include "worker/job/job_options.h"

#include <charconv>
#include <map>
#include <optional>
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

void JobOptions::AddTo(CLI::App* cmd, int64_t episodes_min, const std::string& episodes_help,
                       const std::vector<std::string>& offered) {
  episodes_min_ = episodes_min;
  const std::vector<std::string> tasks = offered.empty() ? TaskNames() : offered;
  std::string task_list;
  for (const auto& n : tasks) task_list += (task_list.empty() ? "" : " | ") + n;
  cmd->add_option("--task", task_, "task: " + task_list)->required();
  cmd->add_option("--seed", seed_, "job seed (integer >= 0)")->required();
  cmd->add_option("--episodes", episodes_, episodes_help)->required();

  // One option per parameter of any task; each applies only to tasks that define it. Its
  // help names those tasks, and each task's default where they differ.
  struct Uses {
    std::optional<ParamDef> def;  // a copy: the definitions may be temporaries
    std::vector<std::string> tasks, defaults, rules;
  };
  std::vector<std::string> order;
  std::map<std::string, Uses> uses;
  auto use = [&](const ParamDef& d, const std::string& task) {
    Uses& u = uses[d.name];
    if (!u.def) {
      u.def = d;
      order.push_back(d.name);
    } else if (task.empty()) {
      return;  // a learner parameter: one entry
    }
    u.tasks.push_back(task);
    u.defaults.push_back(d.default_from.empty() ? ParamValueToDisplayString(d.default_value)
                                                : "the value of " + d.default_from);
    u.rules.push_back(d.RuleText());
  };
  for (const auto& d : LearnerParamDefs()) use(d, "");
  for (const auto& d : EvaluationParamDefs()) use(d, "");
  for (const auto& name : tasks)
    for (const auto& d : FindTask(name)->params) use(d, name);
  // Returns `values` as one text when they are all equal, else "v1 (task1), v2 (task2)".
  auto per_task = [](const std::vector<std::string>& values, const std::vector<std::string>& ts) {
    bool same = true;
    for (const auto& v : values) same &= v == values.front();
    if (same) return values.front();
    std::string s;
    for (size_t i = 0; i < values.size(); ++i)
      s += (i ? ", " : "") + values[i] + " (" + ts[i] + ")";
    return s;
  };
  for (const auto& name : order) {
    const Uses& u = uses.at(name);
    const ParamDef& d = *u.def;
    std::string help = d.help + " [";
    if (d.default_from.empty()) help += "default: " + per_task(u.defaults, u.tasks) + "; ";
    help += per_task(u.rules, u.tasks) + "]";
    if (!u.tasks.front().empty() && u.tasks.size() < tasks.size()) {
      help += " (";
      for (size_t i = 0; i < u.tasks.size(); ++i) help += (i ? ", " : "") + u.tasks[i];
      help += ")";
    }
    cmd->add_option_function<std::string>(
        OptionName(d.name), [this, name = d.name](const std::string& v) { params_[name] = v; },
        help);
  }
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
