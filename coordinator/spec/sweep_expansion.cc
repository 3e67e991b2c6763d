#include "coordinator/spec/sweep_expansion.h"

#include <algorithm>
#include <utility>

#include "common/quote.h"
#include "coordinator/spec/sweep_sample.h"

namespace dpw {
namespace {

// Parses 16 hex digits at `p` into `*out`; false unless every one is a lowercase hex digit.
bool ParseHex64(const char* p, uint64_t* out) {
  uint64_t v = 0;
  for (int i = 0; i < 16; ++i) {
    const char ch = p[i];
    const int d = ch >= '0' && ch <= '9' ? ch - '0' : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : -1;
    if (d < 0) return false;
    v = (v << 4) | static_cast<uint64_t>(d);
  }
  *out = v;
  return true;
}

Status Invalid(const std::string& path, const std::string& why) {
  return Status::InvalidArgument(path + ": " + why);
}

// Returns ok iff `spec` has seeds, no empty grid list and at most kMaxSweepJobs jobs (true
// of every spec ParseSweepSpec returns).
Status CheckExpandable(const SweepSpec& spec) {
  if (spec.seeds.empty())
    return Invalid("seeds",
                   "must be a positive count or a non-empty list of distinct integers >= 0");
  for (const auto& [name, values] : spec.grid)
    if (values.empty()) return Invalid("grid." + name, "must be a non-empty list");
  if (!spec.sample.empty() && spec.samples < 1)
    return Invalid("sample.samples",
                   "must be an integer in [1, " + std::to_string(kMaxSweepJobs) + "]");
  for (const auto& p : spec.sample)
    if (p.dist == SampledParam::Dist::kChoice && p.choices.empty())
      return Invalid("sample." + p.key + ".choice", "must be a non-empty list");
  if (spec.JobCount() > kMaxSweepJobs)
    return Invalid("grid", std::to_string(spec.JobCount()) + " jobs exceed the limit of " +
                               std::to_string(kMaxSweepJobs));
  return Status::Ok();
}

}  // namespace

StatusOr<SweepExpansion> SweepExpansion::Make(const SweepSpec& spec, const TaskLookup& find_task) {
  const TaskSchema* schema = find_task ? find_task(spec.task) : nullptr;
  if (!schema) return Invalid("task", "unknown task " + Quote(spec.task));
  if (Status s = CheckExpandable(spec); !s.ok()) return s;
  SweepExpansion e;
  e.schema_ = schema;
  e.params_ = spec.params;
  e.grid_ = spec.grid;
  for (const auto& p : spec.sample) e.sample_keys_.push_back(p.key);
  e.points_ = SamplePoints(spec);
  if (spec.sample.empty()) e.points_.assign(1, {});
  e.seeds_ = spec.seeds;
  e.episodes_ = spec.episodes;
  e.cells_ = e.points_.size();
  for (const auto& [name, values] : e.grid_) e.cells_ *= values.size();
  // Every cell's job, made once here, so that a bad cell fails before anything is written.
  for (uint64_t c = 0; c < e.cells_; ++c) {
    auto job = MakeJob(
        *schema,
        [&] {
          std::map<std::string, ParamValue> given = e.params_;
          for (auto& [name, value] : e.Cell(c)) given[name] = std::move(value);
          return given;
        }(),
        static_cast<int64_t>(e.seeds_.front()), e.episodes_);
    if (job.ok()) continue;
    if (spec.sample.empty()) return job.status();
    const uint64_t p = c % e.points_.size();
    std::string point;  // the point's values, the first ~200 characters of them
    for (size_t k = 0; k < spec.sample.size(); ++k) {
      if (point.size() > 200) {
        point += " …";
        break;
      }
      point +=
          (k ? " " : "") + spec.sample[k].key + "=" + ParamValueToDisplayString(e.points_[p][k]);
    }
    return Status::InvalidArgument("sample point " + std::to_string(p) + " (" + point +
                                   "): " + job.status().message());
  }
  return e;
}

std::map<std::string, ParamValue> SweepExpansion::Cell(uint64_t c) const {
  std::map<std::string, ParamValue> cell;
  const uint64_t n_points = points_.size();
  const std::vector<ParamValue>& point = points_[c % n_points];
  uint64_t g = c / n_points;
  for (size_t k = grid_.size(); k-- > 0;) {  // the last key fastest
    const uint64_t n = grid_[k].second.size();
    cell[grid_[k].first] = grid_[k].second[g % n];
    g /= n;
  }
  for (size_t k = 0; k < sample_keys_.size(); ++k) cell[sample_keys_[k]] = point[k];
  return cell;
}

void SweepExpansion::Load(uint64_t c) const {
  if (cache_->cell == c) return;
  std::map<std::string, ParamValue> given = params_;
  for (auto& [name, value] : Cell(c)) given[name] = std::move(value);
  // Checked in Make: cannot fail.
  cache_->job = MakeJob(*schema_, given, static_cast<int64_t>(seeds_.front()), episodes_).value();
  cache_->ids.emplace(cache_->job);
  cache_->cell = c;
}

const Job& SweepExpansion::CellJob(uint64_t c) const {
  Load(c);
  return cache_->job;
}

const CellJobIds& SweepExpansion::CellIds(uint64_t c) const {
  Load(c);
  return *cache_->ids;
}

Job SweepExpansion::JobAt(uint64_t i) const {
  Job job = CellJob(i / seeds_.size());
  job.seed = SeedOf(i);
  return job;
}

std::string SweepExpansion::IdAt(uint64_t i) const {
  return CellIds(i / seeds_.size()).Id(SeedOf(i));
}

SweepJobIndex::SweepJobIndex(const SweepExpansion& jobs) {
  entries_.reserve(jobs.size());
  for (uint64_t c = 0; c < jobs.cells(); ++c) {
    const CellJobIds& ids = jobs.CellIds(c);
    for (uint64_t i = c * jobs.seeds(); i < (c + 1) * jobs.seeds(); ++i) {
      const std::string id = ids.Id(jobs.SeedOf(i));
      Entry e{0, 0, i};
      ParseHex64(id.data(), &e.hi);
      ParseHex64(id.data() + 16, &e.lo);
      entries_.push_back(e);
    }
  }
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    return a.hi != b.hi ? a.hi < b.hi : a.lo < b.lo;
  });
}

std::optional<uint64_t> SweepJobIndex::Find(const std::string& id) const {
  Entry key{0, 0, 0};
  if (id.size() != 32 || !ParseHex64(id.data(), &key.hi) || !ParseHex64(id.data() + 16, &key.lo))
    return std::nullopt;
  auto it = std::lower_bound(
      entries_.begin(), entries_.end(), key,
      [](const Entry& a, const Entry& b) { return a.hi != b.hi ? a.hi < b.hi : a.lo < b.lo; });
  if (it == entries_.end() || it->hi != key.hi || it->lo != key.lo) return std::nullopt;
  return it->index;
}

StatusOr<std::vector<SweepJob>> ExpandSweep(const SweepSpec& spec, const TaskLookup& find_task) {
  auto e = SweepExpansion::Make(spec, find_task);
  if (!e.ok()) return e.status();
  std::vector<SweepJob> jobs;
  jobs.reserve(e->size());
  for (uint64_t c = 0; c < e->cells(); ++c) {
    const std::map<std::string, ParamValue> cell = e->Cell(c);
    const Job& job = e->CellJob(c);
    const CellJobIds& ids = e->CellIds(c);
    for (uint64_t s = 0; s < e->seeds(); ++s) {
      SweepJob sj{"", job, cell};
      sj.job.seed = spec.seeds[s];
      sj.id = ids.Id(sj.job.seed);
      jobs.push_back(std::move(sj));
    }
  }
  return jobs;
}

}  // namespace dpw
