// The 95% Student t factor the statistics views use: the t95 table's value for 1..kT95MaxDf
// degrees of freedom, kZ975 beyond it (schema.cc's Ci95Expr: COALESCE(t95.t, z)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "coordinator/stats/student_t.h"

namespace dpw::stats {

// Returns the factor of the views' ci95 for `df` >= 1 degrees of freedom: StudentT95(df)
// (the t95 table's t) up to kT95MaxDf, kZ975 beyond.
double T95Factor(int64_t df);

// T95Factor by degrees of freedom, each computed once (the quantile takes Newton steps on
// the incomplete beta function: per point it was a tenth of a MeanCurves pass). Not
// thread-safe; one per computation.
class T95Cache {
 public:
  // Returns T95Factor(df) for df >= 1.
  double operator()(int64_t df) {
    if (df > kT95MaxDf) return kZ975;
    const std::size_t i = static_cast<std::size_t>(df);
    if (i >= t_.size()) t_.resize(i + 1, -1.0);
    if (t_[i] < 0) t_[i] = StudentT95(static_cast<int>(df));
    return t_[i];
  }

 private:
  std::vector<double> t_;
};

}  // namespace dpw::stats
