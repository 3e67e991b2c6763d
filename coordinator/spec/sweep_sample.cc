#include "coordinator/spec/sweep_sample.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "common/det_math.h"
#include "common/rng.h"
#include "coordinator/spec/sobol.h"

namespace dpw {

ParamValue SampleValue(const SampledParam& p, double u) {
  switch (p.dist) {
    case SampledParam::Dist::kUniform:
      return std::clamp(p.lo + u * (p.hi - p.lo), p.lo, p.hi);
    case SampledParam::Dist::kLogUniform: {
      const double a = DetLog(p.lo), b = DetLog(p.hi);
      return std::clamp(DetExp(a + u * (b - a)), p.lo, p.hi);
    }
    case SampledParam::Dist::kInt: {
      const double v = std::floor(p.lo + u * (p.hi - p.lo + 1.0));
      return static_cast<int64_t>(std::clamp(v, p.lo, p.hi));
    }
    case SampledParam::Dist::kChoice: {
      const size_t k = p.choices.size();
      const auto i = static_cast<size_t>(u * static_cast<double>(k));
      return p.choices[std::min(i, k - 1)];
    }
  }
  return 0.0;
}

std::vector<std::vector<ParamValue>> SamplePoints(const SweepSpec& spec) {
  std::vector<std::vector<ParamValue>> points;
  if (spec.sample.empty() || spec.samples <= 0) return points;
  const size_t d = spec.sample.size();
  const bool sobol = spec.sampler != "random";
  const SobolSequence sequence(static_cast<int>(d), true, spec.sample_seed);
  Rng rng(spec.sample_seed);
  std::set<std::vector<ParamValue>> seen;
  for (int64_t i = 0; i < spec.samples; ++i) {
    std::vector<double> u;
    // Draw i: point i of the sequence, or outputs i·d … i·d + d − 1 of the Rng; either
    // way independent of `samples`, so more samples keep the earlier points.
    if (sobol) {
      u = sequence.Point(static_cast<uint32_t>(i));
    } else {
      u.resize(d);
      for (double& x : u) x = rng.Uniform01();
    }
    std::vector<ParamValue> point(d);
    for (size_t k = 0; k < d; ++k) point[k] = SampleValue(spec.sample[k], u[k]);
    if (seen.insert(point).second) points.push_back(std::move(point));
  }
  return points;
}

std::vector<std::string> CellKeys(const SweepSpec& spec) {
  std::vector<std::string> keys;
  for (const auto& [key, values] : spec.grid) keys.push_back(key);
  for (const auto& p : spec.sample) keys.push_back(p.key);
  return keys;
}

}  // namespace dpw
