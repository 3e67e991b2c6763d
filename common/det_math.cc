#include "common/det_math.h"

#include <cmath>
#include <cstdint>
#include <limits>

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

// ln 2 split so that k · kLn2Hi is exact for |k| < 2^20 (Cody–Waite reduction).
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 with its low 32 bits zero
constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 − kLn2Hi
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kSqrtHalf = 0.70710678118654752440;

// e^r − 1 − r for |r| <= ln2/2 by its Taylor series (terms to r^15/15!: truncation error
// below 3e-19 relative), by Horner's rule.
double ExpKernel(double r) {
  double p = 1.0 / 1307674368000.0;  // 1/15!
  p = p * r + 1.0 / 87178291200.0;   // 1/14!
  p = p * r + 1.0 / 6227020800.0;    // 1/13!
  p = p * r + 1.0 / 479001600.0;     // 1/12!
  p = p * r + 1.0 / 39916800.0;      // 1/11!
  p = p * r + 1.0 / 3628800.0;       // 1/10!
  p = p * r + 1.0 / 362880.0;        // 1/9!
  p = p * r + 1.0 / 40320.0;         // 1/8!
  p = p * r + 1.0 / 5040.0;          // 1/7!
  p = p * r + 1.0 / 720.0;           // 1/6!
  p = p * r + 1.0 / 120.0;           // 1/5!
  p = p * r + 1.0 / 24.0;            // 1/4!
  p = p * r + 1.0 / 6.0;             // 1/3!
  p = p * r + 0.5;                   // 1/2!
  return r * r * p;
}

}  // namespace

double DetLog(double x) {
  if (std::isnan(x) || x < 0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m · 2^e, m in [0.5, 1): exact
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }
  // With f = m − 1 (exact: Sterbenz) and s = f/(2 + f), |s| <= 0.1716:
  // ln m = 2 atanh(s) = 2s + s·R, R = 2s²/3 + 2s⁴/5 + … (terms to s^24: truncation error
  // below 1e-20), and 2s = f − s·f, written as fdlibm does: f − (f²/2 − s·(f²/2 + R)).
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  double p = 2.0 / 25.0;
  for (int k = 23; k >= 3; k -= 2) p = p * z + 2.0 / k;
  const double r = z * p;
  const double hfsq = 0.5 * f * f;
  const double lnm = f - (hfsq - s * (hfsq + r));
  const double k = static_cast<double>(e);
  return (k * kLn2Lo + lnm) + k * kLn2Hi;
}

double DetExp(double x) {
  if (std::isnan(x)) return x;
  if (x > 709.782712893384) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  // k = round(x / ln 2); r = x − k·ln 2 in [−ln2/2, ln2/2] (k·kLn2Hi exact).
  const double t = x * kInvLn2;
  const int k = static_cast<int>(t >= 0 ? t + 0.5 : t - 0.5);
  const double kd = static_cast<double>(k);
  const double hi = x - kd * kLn2Hi;
  const double lo = kd * kLn2Lo;
  const double r = hi - lo;
  const double y = 1.0 + (r + ExpKernel(r));
  return std::ldexp(y, k);  // exact scaling (gradual underflow rounds once)
}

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
