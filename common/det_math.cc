#include "common/det_math.h"

#include <cstdint>

namespace dpw {
namespace {

// π/2 split so that k · kPio2Hi is exact for |k| < 2^20 (Cody–Waite reduction).
constexpr double kPio2Hi = 1.5707963267341256e+00;  // 33 significant bits of π/2
constexpr double kPio2Lo = 6.0771005065061922e-11;  // π/2 − kPio2Hi
constexpr double kTwoOverPi = 0.63661977236758134308;

// sin(r) and cos(r) for |r| <= π/4 by their Taylor series (terms to r^17 / r^18:
// truncation error below 1e-19), evaluated by Horner's rule in r².
double SinKernel(double r) {
  const double z = r * r;
  double p = 1.0 / 355687428096000.0;       // 1/17!
  p = p * z - 1.0 / 1307674368000.0;        // 1/15!
  p = p * z + 1.0 / 6227020800.0;           // 1/13!
  p = p * z - 1.0 / 39916800.0;             // 1/11!
  p = p * z + 1.0 / 362880.0;               // 1/9!
  p = p * z - 1.0 / 5040.0;                 // 1/7!
  p = p * z + 1.0 / 120.0;                  // 1/5!
  p = p * z - 1.0 / 6.0;                    // 1/3!
  return r + r * z * p;
}

double CosKernel(double r) {
  const double z = r * r;
  double p = -1.0 / 6402373705728000.0;     // -1/18!
  p = p * z + 1.0 / 20922789888000.0;       // 1/16!
  p = p * z - 1.0 / 87178291200.0;          // 1/14!
  p = p * z + 1.0 / 479001600.0;            // 1/12!
  p = p * z - 1.0 / 3628800.0;              // 1/10!
  p = p * z + 1.0 / 40320.0;                // 1/8!
  p = p * z - 1.0 / 720.0;                  // 1/6!
  p = p * z + 1.0 / 24.0;                   // 1/4!
  const double h = 0.5 * z;
  // 1 − z/2 + z²·p, with the rounding error of 1 − z/2 carried into the small terms.
  const double w = 1.0 - h;
  return w + (((1.0 - w) - h) + z * z * p);
}

}  // namespace

void SinCos(double x, double* s, double* c) {
  // k = x·2/π rounded half away from zero, as an integer (|x| < 2^62 for the cast).
  const double t = x * kTwoOverPi;
  const int64_t n = static_cast<int64_t>(t >= 0 ? t + 0.5 : t - 0.5);
  const double k = static_cast<double>(n);
  const double r = (x - k * kPio2Hi) - k * kPio2Lo;
  const double sr = SinKernel(r), cr = CosKernel(r);
  switch (n & 3) {  // the quadrant, for negative n too (two's complement)
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
  }
}

}  // namespace dpw
