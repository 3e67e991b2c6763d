#include "coordinator/spec/spec_diff.h"

#include <algorithm>
#include <set>
#include <unordered_set>

#include "common/format_seconds.h"

namespace dpw {
namespace {

using Kind = SpecChange::Kind;
// At most this many values or seed ranges are named in one change.
constexpr size_t kMaxNamed = 8;

// Returns `seeds` (sorted, distinct) as ranges: "3, 5..9, 12".
std::string SeedRanges(const std::vector<uint64_t>& seeds) {
  std::string s;
  size_t named = 0;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (named++ == kMaxNamed) return s + ", …";
    if (!s.empty()) s += ", ";
    s += std::to_string(seeds[i]);
    if (j > i) s += (j == i + 1 ? ", " : "..") + std::to_string(seeds[j]);
    i = j + 1;
  }
  return s;
}

// Returns the values joined with ", " (at most kMaxNamed of them).
std::string ValueList(const std::vector<ParamValue>& values) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) {
    if (i == kMaxNamed) return s + ", …";
    s += (i ? ", " : "") + ParamValueToDisplayString(values[i]);
  }
  return s;
}

// Returns the elements of `a` that are not in `b`, in `a`'s order.
template <typename T>
std::vector<T> Minus(const std::vector<T>& a, const std::vector<T>& b) {
  const std::set<T> in_b(b.begin(), b.end());
  std::vector<T> out;
  for (const T& x : a)
    if (!in_b.count(x)) out.push_back(x);
  return out;
}

// Adds the seed differences.
void DiffSeeds(const SweepSpec& a, const SweepSpec& b, std::vector<SpecChange>* out) {
  std::vector<uint64_t> removed = Minus(a.seeds, b.seeds), added = Minus(b.seeds, a.seeds);
  std::sort(removed.begin(), removed.end());
  std::sort(added.begin(), added.end());
  const auto noun = [](const std::vector<uint64_t>& v) {
    return v.size() == 1 ? "seed " : "seeds ";
  };
  if (!removed.empty())
    out->push_back({Kind::kRemoves, noun(removed) + SeedRanges(removed) + " removed"});
  if (!added.empty()) out->push_back({Kind::kAdds, noun(added) + SeedRanges(added) + " added"});
}

// Adds the differences of [params].
void DiffParams(const SweepSpec& a, const SweepSpec& b, std::vector<SpecChange>* out) {
  for (const auto& [key, value] : a.params) {
    auto it = b.params.find(key);
    if (it == b.params.end())
      out->push_back({Kind::kAlters,
                      "params." + key + " removed (was " + ParamValueToDisplayString(value) + ")"});
    else if (it->second != value)
      out->push_back({Kind::kAlters, "params." + key + " " + ParamValueToDisplayString(value) +
                                         " → " + ParamValueToDisplayString(it->second)});
  }
  for (const auto& [key, value] : b.params)
    if (!a.params.count(key))
      out->push_back(
          {Kind::kAlters, "params." + key + " " + ParamValueToDisplayString(value) + " added"});
}

// Returns the grid list of `key` in `spec`, or nullptr.
const std::vector<ParamValue>* GridList(const SweepSpec& spec, const std::string& key) {
  for (const auto& [k, values] : spec.grid)
    if (k == key) return &values;
  return nullptr;
}

// Adds the differences of [grid].
void DiffGrid(const SweepSpec& a, const SweepSpec& b, std::vector<SpecChange>* out) {
  for (const auto& [key, values] : a.grid) {
    const std::vector<ParamValue>* now = GridList(b, key);
    if (!now) {
      out->push_back({Kind::kAlters, "grid." + key + " removed (was " + ValueList(values) + ")"});
      continue;
    }
    const auto removed = Minus(values, *now), added = Minus(*now, values);
    if (!removed.empty())
      out->push_back({Kind::kRemoves, "grid." + key + ": " + ValueList(removed) + " removed"});
    if (!added.empty())
      out->push_back({Kind::kAdds, "grid." + key + ": " + ValueList(added) + " added"});
  }
  for (const auto& [key, values] : b.grid)
    if (!GridList(a, key))
      out->push_back({Kind::kAlters, "grid." + key + " added (" + ValueList(values) + ")"});
}

// Returns `p`'s distribution as written in a spec: "uniform [0.05, 0.5]".
std::string DistText(const SampledParam& p) {
  const auto range = [&](const char* name) {
    return std::string(name) + " [" + ParamValueToDisplayString(p.lo) + ", " +
           ParamValueToDisplayString(p.hi) + "]";
  };
  switch (p.dist) {
    case SampledParam::Dist::kUniform:
      return range("uniform");
    case SampledParam::Dist::kLogUniform:
      return range("loguniform");
    case SampledParam::Dist::kInt:
      return range("int");
    case SampledParam::Dist::kChoice:
      return "choice [" + ValueList(p.choices) + "]";
  }
  return "";
}

// Returns the sampled parameter `key` of `spec`, or nullptr.
const SampledParam* Sampled(const SweepSpec& spec, const std::string& key) {
  for (const auto& p : spec.sample)
    if (p.key == key) return &p;
  return nullptr;
}

// Adds the differences of [sample].
void DiffSample(const SweepSpec& a, const SweepSpec& b, std::vector<SpecChange>* out) {
  if (a.sample.empty() != b.sample.empty()) {
    out->push_back({Kind::kAlters, a.sample.empty() ? "[sample] added" : "[sample] removed"});
    return;
  }
  if (a.sample.empty()) return;
  if (a.samples != b.samples)
    out->push_back(
        {a.samples < b.samples ? Kind::kAdds : Kind::kRemoves,
         "sample.samples " + std::to_string(a.samples) + " → " + std::to_string(b.samples)});
  if (a.sampler != b.sampler)
    out->push_back({Kind::kAlters, "sample.sampler " + a.sampler + " → " + b.sampler});
  if (a.sample_seed != b.sample_seed)
    out->push_back({Kind::kAlters, "sample.sample_seed " + std::to_string(a.sample_seed) + " → " +
                                       std::to_string(b.sample_seed)});
  for (const auto& p : a.sample) {
    const SampledParam* q = Sampled(b, p.key);
    if (!q) {
      out->push_back({Kind::kAlters, "sample." + p.key + " removed (was " + DistText(p) + ")"});
    } else if (DistText(p) != DistText(*q) || p.lo != q->lo || p.hi != q->hi ||
               p.choices != q->choices) {
      out->push_back({Kind::kAlters, "sample." + p.key + " " + DistText(p) + " → " + DistText(*q)});
    }
  }
  for (const auto& q : b.sample)
    if (!Sampled(a, q.key))
      out->push_back({Kind::kAlters, "sample." + q.key + " added (" + DistText(q) + ")"});
  // The sampled keys' order is the order of the coordinates: another order draws other
  // points.
  std::vector<std::string> ka, kb;
  for (const auto& p : a.sample)
    if (Sampled(b, p.key)) ka.push_back(p.key);
  for (const auto& q : b.sample)
    if (Sampled(a, q.key)) kb.push_back(q.key);
  if (ka != kb) out->push_back({Kind::kAlters, "the order of the sampled keys changed"});
}

// Adds the differences that define no job.
void DiffOthers(const SweepSpec& a, const SweepSpec& b, std::vector<SpecChange>* out) {
  if (a.description != b.description) out->push_back({Kind::kNoJobs, "description changed"});
  if (a.max_attempts != b.max_attempts)
    out->push_back({Kind::kNoJobs, "max_attempts " + std::to_string(a.max_attempts) + " → " +
                                       std::to_string(b.max_attempts)});
  if (a.job_timeout_s != b.job_timeout_s)
    out->push_back({Kind::kNoJobs, "job_timeout " + FormatSeconds(a.job_timeout_s) + " → " +
                                       FormatSeconds(b.job_timeout_s)});
}

}  // namespace

std::vector<SpecChange> DiffSweepSpecs(const SweepSpec& a, const SweepSpec& b) {
  std::vector<SpecChange> out;
  if (a.task != b.task) out.push_back({Kind::kAlters, "task " + a.task + " → " + b.task});
  if (a.episodes != b.episodes)
    out.push_back({Kind::kAlters,
                   "episodes " + std::to_string(a.episodes) + " → " + std::to_string(b.episodes)});
  DiffSeeds(a, b, &out);
  DiffParams(a, b, &out);
  DiffGrid(a, b, &out);
  DiffSample(a, b, &out);
  DiffOthers(a, b, &out);
  return out;
}

std::string JoinChanges(const std::vector<SpecChange>& changes) {
  std::string s;
  for (const auto& c : changes) s += (s.empty() ? "" : "; ") + c.what;
  return s;
}

GrowthPlan PlanGrowth(const std::vector<std::string>& stored_ids,
                      const std::vector<SweepJob>& new_jobs) {
  GrowthPlan plan;
  const std::unordered_set<std::string> stored(stored_ids.begin(), stored_ids.end());
  std::unordered_set<std::string> fresh;
  fresh.reserve(new_jobs.size());
  for (size_t i = 0; i < new_jobs.size(); ++i) {
    fresh.insert(new_jobs[i].id);
    if (!stored.count(new_jobs[i].id)) plan.added.push_back(i);
  }
  for (const auto& id : stored)
    if (!fresh.count(id)) ++plan.missing;
  return plan;
}

GrowthPlan PlanGrowth(const std::vector<std::string>& stored_ids, const SweepExpansion& new_jobs) {
  GrowthPlan plan;
  const SweepJobIndex fresh(new_jobs);
  const std::unordered_set<std::string> stored(stored_ids.begin(), stored_ids.end());
  for (const auto& id : stored)
    if (!fresh.Find(id)) ++plan.missing;
  for (uint64_t i = 0; i < new_jobs.size(); ++i)
    if (!stored.count(new_jobs.IdAt(i))) plan.added.push_back(i);
  return plan;
}

std::string GrowthRefusal(const std::string& name, size_t missing,
                          const std::vector<SpecChange>& changes) {
  std::vector<SpecChange> defining;
  bool alters = false;
  for (const auto& c : changes) {
    if (c.kind == Kind::kNoJobs) continue;
    defining.push_back(c);
    alters = alters || c.kind == Kind::kAlters;
  }
  const bool drops = !alters && !defining.empty();
  std::string what = drops ? "drop " + std::to_string(missing) + (missing == 1 ? " job" : " jobs")
                           : "change " + std::to_string(missing) + " of its jobs";
  const std::string diff = defining.empty() ? "its jobs differ" : JoinChanges(defining);
  return "sweep " + name + " already exists and this spec would " + what + ": " + diff +
         "; use a new sweep name (done jobs with the same parameters are reused)";
}

}  // namespace dpw
