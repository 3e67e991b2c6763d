#include "coordinator/stats/t95.h"

namespace dpw::stats {

double T95Factor(int64_t df) {
  if (df > kT95MaxDf) return kZ975;
  return StudentT95(static_cast<int>(df));
}

}  // namespace dpw::stats
