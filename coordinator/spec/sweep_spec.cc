#include "coordinator/spec/sweep_spec.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "common/job_id.h"
#include "common/quote.h"
#include "coordinator/spec/sobol.h"
#include "coordinator/spec/sweep_sample.h"
#include "coordinator/spec/toml_limits.h"

namespace dpw {
namespace {

constexpr int64_t kMaxAttempts = 100;
constexpr size_t kMaxNameLength = 64;
constexpr char kNameRule[] =
    "a string of 1..64 characters from [A-Za-z0-9._-] that starts with a letter or digit";
constexpr double kMinJobTimeout = 1.0;       // s
constexpr double kMaxJobTimeout = 604800.0;  // s: 7 days
constexpr char kSeedsRule[] = "a positive count or a non-empty list of distinct integers >= 0";
const char* const kTopLevelKeys[] = {"name",        "task",         "seeds",       "episodes",
                                     "description", "max_attempts", "job_timeout", "params",
                                     "grid",        "sample"};
// The settings of a [sample] table; its other keys are parameters.
const char* const kSampleSettings[] = {"samples", "sampler", "sample_seed"};
const char* const kDistributions[] = {"uniform", "loguniform", "int", "choice"};

// The parameter definitions of a task, by name.
using DefsByName = std::map<std::string, const ParamDef*>;
// A table entry: its key and its value.
using Entry = std::pair<std::string, const toml::node*>;

// The seeds as given: a count (0..count-1) or an explicit list.
struct SeedList {
  bool is_count = true;
  uint64_t count = 0;
  std::vector<uint64_t> list;

  uint64_t size() const { return is_count ? count : list.size(); }
};

// Returns an InvalidArgument error "<path>: <why>".
Status Invalid(const std::string& path, const std::string& why) {
  return Status::InvalidArgument(path + ": " + why);
}

// Returns a short description of a TOML value for error messages: the value of a number
// or string, else its type.
std::string Describe(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::integer:
      return std::to_string(n.as_integer()->get());
    case toml::node_type::floating_point:
      return ParamValueToString(n.as_floating_point()->get());
    case toml::node_type::string:
      return Quote(n.as_string()->get());
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "a list";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date or time";
  }
}

// Returns the entries of `t` in file order (toml++ keeps tables sorted by key).
std::vector<Entry> InFileOrder(const toml::table& t) {
  std::vector<std::pair<toml::source_position, Entry>> keyed;
  for (auto&& [key, node] : t)
    keyed.push_back({key.source().begin, {std::string(key.str()), &node}});
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Entry> entries;
  for (auto& k : keyed) entries.push_back(std::move(k.second));
  return entries;
}

// Returns `items` joined with ", ".
template <typename Range>
std::string Join(const Range& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + std::string(item);
  return s;
}

// Returns the document parsed from `text`, or an error with the line and column.
StatusOr<toml::table> ParseToml(const std::string& text) {
  if (Status limits = CheckTomlLimits(text); !limits.ok()) return limits;
  try {
    return toml::parse(std::string_view(text));
  } catch (const toml::parse_error& e) {
    const std::string why = Escape(e.description(), 2 * kQuoteMaxChars);
    return Status::InvalidArgument("TOML syntax error at line " +
                                   std::to_string(e.source().begin.line) + ", column " +
                                   std::to_string(e.source().begin.column) + ": " + why);
  }
}

// Returns ok iff every top-level key of `root` is known.
Status CheckTopLevelKeys(const toml::table& root) {
  for (const auto& [key, node] : InFileOrder(root)) {
    if (std::find(std::begin(kTopLevelKeys), std::end(kTopLevelKeys), key) ==
        std::end(kTopLevelKeys))
      return Status::InvalidArgument("unknown key " + Quote(key) +
                                     " (allowed: " + Join(kTopLevelKeys) + ")");
  }
  return Status::Ok();
}

// Returns the node of required key `key`, or an error naming the key and `rule`.
StatusOr<const toml::node*> Required(const toml::table& root, const std::string& key,
                                     const std::string& rule) {
  const toml::node* n = root.get(key);
  if (!n) return Invalid(key, "required key is missing (must be " + rule + ")");
  return n;
}

// Returns true iff `name` satisfies kNameRule.
bool IsValidName(const std::string& name) { return IsValidSweepName(name); }

// Sets spec->name from the required key `name`.
Status ParseName(const toml::table& root, SweepSpec* spec) {
  auto n = Required(root, "name", kNameRule);
  if (!n.ok()) return n.status();
  const auto* s = (*n)->as_string();
  if (!s || !IsValidName(s->get()))
    return Invalid("name", std::string("must be ") + kNameRule + ", got " + Describe(**n));
  spec->name = s->get();
  return Status::Ok();
}

// Sets spec->task and *schema from the required key `task`.
Status ParseTask(const toml::table& root, const TaskLookup& find_task,
                 const std::vector<std::string>& known_tasks, SweepSpec* spec,
                 const TaskSchema** schema) {
  auto n = Required(root, "task", "the name of a task");
  if (!n.ok()) return n.status();
  const auto* s = (*n)->as_string();
  if (!s) return Invalid("task", "must be the name of a task, got " + Describe(**n));
  *schema = find_task ? find_task(s->get()) : nullptr;
  if (!*schema) {
    std::string known = known_tasks.empty() ? "" : " (known: " + Join(known_tasks) + ")";
    return Invalid("task", "unknown task " + Quote(s->get()) + known);
  }
  spec->task = s->get();
  return Status::Ok();
}

// Returns the error for a seeds list element at `index`.
Status BadSeed(size_t index, const std::string& why) {
  return Invalid("seeds[" + std::to_string(index) + "]",
                 why + " (must be " + std::string(kSeedsRule) + ")");
}

// Sets *seeds from the list `list`: non-empty, integers >= 0, distinct.
Status ParseSeedList(const toml::array& list, SeedList* seeds) {
  if (list.empty()) return Invalid("seeds", std::string("must be ") + kSeedsRule + ", got []");
  std::set<uint64_t> seen;
  for (size_t i = 0; i < list.size(); ++i) {
    const auto* v = list[i].as_integer();
    if (!v) return BadSeed(i, "expected an integer, got " + Describe(list[i]));
    if (v->get() < 0) return BadSeed(i, "seed " + std::to_string(v->get()) + " is negative");
    const auto seed = static_cast<uint64_t>(v->get());
    if (!seen.insert(seed).second) return BadSeed(i, "duplicate seed " + std::to_string(seed));
    seeds->list.push_back(seed);
  }
  seeds->is_count = false;
  return Status::Ok();
}

// Sets *seeds from the required key `seeds`: a positive count or a list.
Status ParseSeeds(const toml::table& root, SeedList* seeds) {
  auto n = Required(root, "seeds", kSeedsRule);
  if (!n.ok()) return n.status();
  if (const auto* list = (*n)->as_array()) return ParseSeedList(*list, seeds);
  const auto* count = (*n)->as_integer();
  if (!count || count->get() < 1)
    return Invalid("seeds", std::string("must be ") + kSeedsRule + ", got " + Describe(**n));
  seeds->is_count = true;
  seeds->count = static_cast<uint64_t>(count->get());
  return Status::Ok();
}

// Sets *out from the integer at `n` if it is in [lo, hi], else an error naming `key`.
Status ParseIntegerIn(const toml::node& n, const std::string& key, int64_t lo, int64_t hi,
                      int64_t* out) {
  const auto* v = n.as_integer();
  if (!v || v->get() < lo || v->get() > hi)
    return Invalid(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                            "], got " + Describe(n));
  *out = v->get();
  return Status::Ok();
}

// Sets spec->episodes from the required key `episodes`.
Status ParseEpisodes(const toml::table& root, SweepSpec* spec) {
  auto n = Required(root, "episodes", "an integer in [1, " + std::to_string(kMaxEpisodes) + "]");
  if (!n.ok()) return n.status();
  return ParseIntegerIn(**n, "episodes", 1, kMaxEpisodes, &spec->episodes);
}

// Sets the optional description, max_attempts and job_timeout of *spec.
Status ParseOptionals(const toml::table& root, SweepSpec* spec) {
  if (const toml::node* n = root.get("description")) {
    const auto* s = n->as_string();
    if (!s) return Invalid("description", "must be a string, got " + Describe(*n));
    spec->description = s->get();
  }
  if (const toml::node* n = root.get("max_attempts")) {
    Status s = ParseIntegerIn(*n, "max_attempts", 1, kMaxAttempts, &spec->max_attempts);
    if (!s.ok()) return s;
  }
  if (const toml::node* n = root.get("job_timeout")) {
    const std::optional<double> t = n->value_exact<double>();
    const std::optional<int64_t> ti = n->value_exact<int64_t>();
    const double v = t ? *t : ti ? static_cast<double>(*ti) : 0.0;
    if ((!t && !ti) || !(v >= kMinJobTimeout && v <= kMaxJobTimeout))
      return Invalid("job_timeout",
                     "must be a number of seconds in [1, 604800] (7 days), got " + Describe(*n));
    spec->job_timeout_s = v;
  }
  return Status::Ok();
}

// Returns what a value of `def` must be as a TOML type, for messages.
std::string ExpectedType(const ParamDef& def) {
  if (def.kind == ParamKind::kChoice) return "a string";
  return def.kind == ParamKind::kInt ? "an integer" : "a number";
}

// Returns the value at `n` checked against `def`, or an error naming `path` and the rule.
StatusOr<ParamValue> ParseParamValue(const toml::node& n, const ParamDef& def,
                                     const std::string& path) {
  ParamValue raw;
  if (const auto* i = n.as_integer()) {
    raw = i->get();
  } else if (const auto* d = n.as_floating_point()) {
    raw = d->get();
  } else if (const auto* s = n.as_string()) {
    raw = s->get();
  } else {
    return Invalid(path, "expected " + ExpectedType(def) + ", got " + Describe(n) + " (must be " +
                             def.RuleText() + ")");
  }
  auto checked = def.Check(raw);
  if (checked.ok()) return checked;
  std::string why = checked.status().message();
  const std::string prefix = def.name + ": ";
  if (why.compare(0, prefix.size(), prefix) == 0) why.erase(0, prefix.size());
  return Invalid(path, why);
}

// Returns the definition of parameter `name`, or an error naming `path`.
StatusOr<const ParamDef*> FindDef(const DefsByName& defs, const std::string& name,
                                  const std::string& path, const std::string& task) {
  auto it = defs.find(name);
  if (it == defs.end()) return Invalid(path, "unknown parameter for task " + task);
  return it->second;
}

// Returns the table at optional key `key` (nullptr when absent), or an error.
StatusOr<const toml::table*> OptionalTable(const toml::table& root, const std::string& key) {
  const toml::node* n = root.get(key);
  if (!n) return static_cast<const toml::table*>(nullptr);
  const auto* t = n->as_table();
  if (!t) return Invalid(key, "must be a table of parameters, got " + Describe(*n));
  return t;
}

// Sets spec->params from the optional table [params].
Status ParseParams(const toml::table& root, const DefsByName& defs, SweepSpec* spec) {
  auto table = OptionalTable(root, "params");
  if (!table.ok()) return table.status();
  if (!*table) return Status::Ok();
  for (const auto& [name, node] : InFileOrder(**table)) {
    const std::string path = "params." + KeyText(name);
    auto def = FindDef(defs, name, path, spec->task);
    if (!def.ok()) return def.status();
    auto value = ParseParamValue(*node, **def, path);
    if (!value.ok()) return value.status();
    spec->params[name] = *value;
  }
  return Status::Ok();
}

// Returns the validated, duplicate-free values of the grid list at `n` for `def`.
StatusOr<std::vector<ParamValue>> ParseGridList(const toml::node& n, const ParamDef& def,
                                                const std::string& path) {
  const auto* list = n.as_array();
  if (!list || list->empty()) return Invalid(path, "must be a non-empty list, got " + Describe(n));
  std::vector<ParamValue> values;
  std::set<ParamValue> seen;
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string item_path = path + "[" + std::to_string(i) + "]";
    auto value = ParseParamValue((*list)[i], def, item_path);
    if (!value.ok()) return value.status();
    if (!seen.insert(*value).second)
      return Invalid(item_path, "duplicate value " + ParamValueToString(*value) +
                                    " (the values of a grid list must be distinct)");
    values.push_back(*value);
  }
  return values;
}

// Sets spec->grid from the optional table [grid]; requires spec->params set.
Status ParseGrid(const toml::table& root, const DefsByName& defs, SweepSpec* spec) {
  auto table = OptionalTable(root, "grid");
  if (!table.ok()) return table.status();
  if (!*table) return Status::Ok();
  for (const auto& [name, node] : InFileOrder(**table)) {
    const std::string path = "grid." + KeyText(name);
    auto def = FindDef(defs, name, path, spec->task);
    if (!def.ok()) return def.status();
    if (spec->params.count(name))
      return Invalid(path, "also given in [params] (a parameter is either fixed or swept)");
    auto values = ParseGridList(*node, **def, path);
    if (!values.ok()) return values.status();
    spec->grid.emplace_back(name, std::move(values).value());
  }
  return Status::Ok();
}

// Returns the number in `n` (a TOML integer or float), or nullopt.
std::optional<double> NumberOf(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* d = n.as_floating_point()) return d->get();
  return std::nullopt;
}

// Sets p->lo, p->hi from the range [lo, hi] at `n` (`path`) for `def`: two numbers
// (integers for kInt), lo < hi, both valid values of the parameter; lo > 0 for kLogUniform.
Status ParseRange(const toml::node& n, const ParamDef& def, const std::string& path,
                  SampledParam* p) {
  const bool ints = p->dist == SampledParam::Dist::kInt;
  const std::string rule =
      ints ? "a list [lo, hi] of two integers, lo < hi" : "a list [lo, hi] of two numbers, lo < hi";
  const auto* list = n.as_array();
  if (!list || list->size() != 2) return Invalid(path, "must be " + rule + ", got " + Describe(n));
  std::optional<double> ends[2];
  for (size_t i = 0; i < 2; ++i) {
    const toml::node& e = (*list)[i];
    ends[i] = ints ? (e.as_integer() ? NumberOf(e) : std::nullopt) : NumberOf(e);
    if (!ends[i])
      return Invalid(
          path + "[" + std::to_string(i) + "]",
          "must be " + std::string(ints ? "an integer" : "a number") + ", got " + Describe(e));
    auto checked = ParseParamValue(e, def, path + "[" + std::to_string(i) + "]");
    if (!checked.ok()) return checked.status();
  }
  if (!(*ends[0] < *ends[1]))
    return Invalid(path, "lo must be below hi (must be " + rule + "), got [" +
                             ParamValueToDisplayString(*ends[0]) + ", " +
                             ParamValueToDisplayString(*ends[1]) + "]");
  if (p->dist == SampledParam::Dist::kLogUniform && !(*ends[0] > 0))
    return Invalid(
        path, "lo must be > 0 for a log-uniform range, got " + ParamValueToDisplayString(*ends[0]));
  p->lo = *ends[0];
  p->hi = *ends[1];
  return Status::Ok();
}

// Returns the sampled parameter `name` of [sample] from its table at `n`.
StatusOr<SampledParam> ParseSampledParam(const std::string& name, const toml::node& n,
                                         const ParamDef& def) {
  const std::string path = "sample." + KeyText(name);
  const std::string forms =
      "a table with one of uniform = [lo, hi], loguniform = [lo, hi], "
      "int = [lo, hi], choice = [...]";
  const auto* t = n.as_table();
  if (!t || t->size() != 1)
    return Invalid(path, "must be " + forms + ", got " +
                             (t ? std::to_string(t->size()) + " keys" : Describe(n)));
  const auto it = t->begin();  // toml++'s *it refers into the iterator: keep it alive
  const std::string dist(it->first.str());
  const toml::node& dist_node = it->second;
  const std::string dist_path = path + "." + KeyText(dist);
  SampledParam p;
  p.key = name;
  if (dist == "uniform" || dist == "loguniform") {
    if (def.kind != ParamKind::kReal)
      return Invalid(dist_path,
                     "is for real parameters; " + name + " is " +
                         (def.kind == ParamKind::kInt ? "an integer parameter (use "
                                                        "int = [lo, hi] or choice)"
                                                      : "a choice (use choice = [...])"));
    p.dist = dist == "uniform" ? SampledParam::Dist::kUniform : SampledParam::Dist::kLogUniform;
  } else if (dist == "int") {
    if (def.kind != ParamKind::kInt)
      return Invalid(dist_path, "is for integer parameters; " + name + " is " +
                                    (def.kind == ParamKind::kReal
                                         ? "a real parameter (use uniform or loguniform)"
                                         : "a choice (use choice = [...])"));
    p.dist = SampledParam::Dist::kInt;
  } else if (dist == "choice") {
    p.dist = SampledParam::Dist::kChoice;
    auto values = ParseGridList(dist_node, def, dist_path);
    if (!values.ok()) return values.status();
    p.choices = std::move(values).value();
    return p;
  } else {
    return Invalid(dist_path, "unknown distribution (allowed: " + Join(kDistributions) + ")");
  }
  Status s = ParseRange(dist_node, def, dist_path, &p);
  if (!s.ok()) return s;
  return p;
}

// Sets spec->samples, sampler and sample_seed from the settings of [sample] `t`.
Status ParseSampleSettings(const toml::table& t, SweepSpec* spec) {
  const toml::node* n = t.get("samples");
  if (!n)
    return Invalid("sample.samples", "required key is missing (must be an integer in [1, " +
                                         std::to_string(kMaxSweepJobs) + "])");
  Status s =
      ParseIntegerIn(*n, "sample.samples", 1, static_cast<int64_t>(kMaxSweepJobs), &spec->samples);
  if (!s.ok()) return s;
  if (const toml::node* m = t.get("sampler")) {
    const auto* str = m->as_string();
    if (!str || (str->get() != "sobol" && str->get() != "random"))
      return Invalid("sample.sampler", "must be \"sobol\" or \"random\", got " + Describe(*m));
    spec->sampler = str->get();
  }
  if (const toml::node* m = t.get("sample_seed")) {
    int64_t seed = 0;
    s = ParseIntegerIn(*m, "sample.sample_seed", 0, INT64_MAX, &seed);
    if (!s.ok()) return s;
    spec->sample_seed = static_cast<uint64_t>(seed);
  }
  return Status::Ok();
}

// Sets spec->sample and its settings from the optional table [sample]; requires
// spec->params and spec->grid set.
Status ParseSample(const toml::table& root, const DefsByName& defs, SweepSpec* spec) {
  const toml::node* node = root.get("sample");
  if (!node) return Status::Ok();
  const auto* table = node->as_table();
  if (!table)
    return Invalid("sample",
                   "must be a table (samples = N and one table per sampled "
                   "parameter), got " +
                       Describe(*node));
  Status s = ParseSampleSettings(*table, spec);
  if (!s.ok()) return s;
  for (const auto& [name, n] : InFileOrder(*table)) {
    if (std::find(std::begin(kSampleSettings), std::end(kSampleSettings), name) !=
        std::end(kSampleSettings))
      continue;
    const std::string path = "sample." + KeyText(name);
    auto def = FindDef(defs, name, path, spec->task);
    if (!def.ok()) return def.status();
    if (spec->params.count(name))
      return Invalid(path, "also given in [params] (a parameter is fixed, swept or sampled)");
    for (const auto& [key, values] : spec->grid)
      if (key == name)
        return Invalid(path, "also given in [grid] (a parameter is fixed, swept or sampled)");
    auto p = ParseSampledParam(name, *n, **def);
    if (!p.ok()) return p.status();
    spec->sample.push_back(std::move(p).value());
  }
  if (spec->sample.empty())
    return Invalid("sample",
                   "no parameter to sample (give e.g. alpha = { uniform = [0.05, 0.5] })");
  if (spec->sampler == "sobol" && spec->sample.size() > static_cast<size_t>(kSobolMaxDims))
    return Invalid("sample",
                   std::to_string(spec->sample.size()) + " sampled parameters exceed " +
                       std::to_string(kSobolMaxDims) +
                       ", the dimensions of the Sobol sampler (use sampler = \"random\")");
  return Status::Ok();
}

// Returns the number of jobs of `grid` × `samples` × `seeds`, saturated at UINT64_MAX.
uint64_t CountJobs(const std::vector<std::pair<std::string, std::vector<ParamValue>>>& grid,
                   uint64_t samples, uint64_t seeds) {
  uint64_t n = seeds;
  if (__builtin_mul_overflow(n, samples, &n)) return UINT64_MAX;
  for (const auto& [name, values] : grid) {
    if (__builtin_mul_overflow(n, static_cast<uint64_t>(values.size()), &n)) return UINT64_MAX;
  }
  return n;
}

// Returns the number of sample draws of `spec`: 1 without a [sample] table.
uint64_t SampleCount(const SweepSpec& spec) {
  return spec.sample.empty() ? 1 : static_cast<uint64_t>(std::max<int64_t>(spec.samples, 0));
}

// Returns ok iff the sweep has at most kMaxSweepJobs jobs.
Status CheckJobLimit(const SweepSpec& spec, const SeedList& seeds) {
  const uint64_t n = CountJobs(spec.grid, SampleCount(spec), seeds.size());
  if (n <= kMaxSweepJobs) return Status::Ok();
  const std::string count = n == UINT64_MAX ? "more than " + std::to_string(n) : std::to_string(n);
  return Invalid(!spec.sample.empty() ? "sample"
                 : spec.grid.empty()  ? "seeds"
                                      : "grid",
                 count + " jobs exceed the limit of " + std::to_string(kMaxSweepJobs));
}

// Returns the seeds of `seeds` in order (a count N gives 0..N-1).
std::vector<uint64_t> Materialize(SeedList seeds) {
  if (!seeds.is_count) return std::move(seeds.list);
  std::vector<uint64_t> out(seeds.count);
  for (uint64_t i = 0; i < seeds.count; ++i) out[i] = i;
  return out;
}

// Returns the grid values of the cell at `index` (one index per grid key).
std::map<std::string, ParamValue> CellAt(
    const std::vector<std::pair<std::string, std::vector<ParamValue>>>& grid,
    const std::vector<size_t>& index) {
  std::map<std::string, ParamValue> cell;
  for (size_t k = 0; k < grid.size(); ++k) cell[grid[k].first] = grid[k].second[index[k]];
  return cell;
}

// Returns the job of `spec`'s cell `cell` with seed seeds[0].
StatusOr<Job> CellJob(const SweepSpec& spec, const TaskSchema& schema,
                      const std::map<std::string, ParamValue>& cell) {
  std::map<std::string, ParamValue> given = spec.params;
  for (const auto& [name, value] : cell) given[name] = value;
  return MakeJob(schema, given, static_cast<int64_t>(spec.seeds.front()), spec.episodes);
}

// Fills *spec from `root`, validating everything.
Status ParseInto(const toml::table& root, const TaskLookup& find_task,
                 const std::vector<std::string>& known_tasks, SweepSpec* spec) {
  const TaskSchema* schema = nullptr;
  SeedList seeds;
  Status s = CheckTopLevelKeys(root);
  if (s.ok()) s = ParseName(root, spec);
  if (s.ok()) s = ParseTask(root, find_task, known_tasks, spec, &schema);
  if (s.ok()) s = ParseSeeds(root, &seeds);
  if (s.ok()) s = ParseEpisodes(root, spec);
  if (s.ok()) s = ParseOptionals(root, spec);
  if (!s.ok()) return s;
  const std::vector<ParamDef> defs = JobParamDefs(*schema);
  DefsByName by_name;
  for (const auto& d : defs) by_name[d.name] = &d;
  s = ParseParams(root, by_name, spec);
  if (s.ok()) s = ParseGrid(root, by_name, spec);
  if (s.ok()) s = ParseSample(root, by_name, spec);
  if (s.ok()) s = CheckJobLimit(*spec, seeds);
  if (!s.ok()) return s;
  spec->seeds = Materialize(std::move(seeds));
  // Every value is checked; one job of the first cell catches cross-field rules (of the
  // other sampled points, ExpandSweep).
  std::map<std::string, ParamValue> cell =
      CellAt(spec->grid, std::vector<size_t>(spec->grid.size()));
  for (const auto& p : spec->sample) cell[p.key] = SampleValue(p, 0.0);  // every lo
  auto job = CellJob(*spec, *schema, cell);
  return job.ok() ? Status::Ok() : job.status();
}

}  // namespace

bool IsValidSweepName(const std::string& name) {
  if (name.empty() || name.size() > kMaxNameLength) return false;
  const auto alnum = [](char ch) {
    return (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9');
  };
  return alnum(name[0]) && std::all_of(name.begin(), name.end(), [&](char ch) {
           return alnum(ch) || ch == '.' || ch == '_' || ch == '-';
         });
}

std::string SweepNameProblem(const std::string& name) {
  if (IsValidSweepName(name)) return "";
  return std::string("must be ") + kNameRule + ", got " + Quote(name);
}

uint64_t SweepSpec::JobCount() const { return CountJobs(grid, SampleCount(*this), seeds.size()); }

StatusOr<SweepSpec> ParseSweepSpec(const std::string& toml_text, const TaskLookup& find_task,
                                   const std::vector<std::string>& known_tasks) {
  auto root = ParseToml(toml_text);
  if (!root.ok()) return root.status();
  SweepSpec spec;
  Status s = ParseInto(*root, find_task, known_tasks, &spec);
  if (!s.ok()) return s;
  spec.source = toml_text;
  return spec;
}

StatusOr<SweepSpec> LoadSweepSpec(const std::string& path, const TaskLookup& find_task,
                                  const std::vector<std::string>& known_tasks) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IoError("cannot open sweep spec '" + path + "': " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::IoError("cannot read sweep spec '" + path + "'");
  return ParseSweepSpec(text.str(), find_task, known_tasks);
}

}  // namespace dpw
