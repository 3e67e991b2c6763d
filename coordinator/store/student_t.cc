#include "coordinator/store/student_t.h"

namespace dpw::store {
namespace {

// t_{0.975, df} for df = 1..30, computed with mpmath (regularized incomplete beta, 30
// digits) and rounded to 17 significant digits.
constexpr double kTable[30] = {
    12.706204736174705, 4.3026527297494639, 3.1824463052837096, 2.7764451051977944,
    2.5705818356363155, 2.4469118511449700, 2.3646242515927853, 2.3060041352041667,
    2.2621571627982055, 2.2281388519862747, 2.2009851600916399, 2.1788128296672289,
    2.1603686564627925, 2.1447866879178038, 2.1314495455597757, 2.1199052992212547,
    2.1098155778333171, 2.1009220402410385, 2.0930240544083098, 2.0859634472658648,
    2.0796138447276804, 2.0738730679040262, 2.0686576104190487, 2.0638985616280258,
    2.0595385527532977, 2.0555294386428732, 2.0518305164802856, 2.0484071417952452,
    2.0452296421327043, 2.0422724563012383,
};

}  // namespace

double StudentT95(int df) {
  if (df < 1) return 0.0;
  if (df <= 30) return kTable[df - 1];
  // Cornish–Fisher expansion of the t quantile in the normal quantile z (Abramowitz &
  // Stegun 26.7.5).
  const double z = kZ975, z2 = z * z;
  const double z3 = z2 * z, z5 = z3 * z2, z7 = z5 * z2, z9 = z7 * z2;
  const double g1 = (z3 + z) / 4.0;
  const double g2 = (5.0 * z5 + 16.0 * z3 + 3.0 * z) / 96.0;
  const double g3 = (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / 384.0;
  const double g4 = (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z) / 92160.0;
  const double v = 1.0 / df;
  return z + v * (g1 + v * (g2 + v * (g3 + v * g4)));
}

}  // namespace dpw::store
