// Elementary functions with the same result bits on every host: plain IEEE-754 double
// arithmetic in a fixed order (the build forbids FMA contraction), no libm. For values
// that enter a job's curve, where libm's choice of code path per CPU could change the
// last bit (docs/design.md §6).
#pragma once

namespace dpw {

// Sets *s = sin(x) and *c = cos(x). Error within ~2e-16 (absolute) for |x| <= 1e5;
// bit-identical across hosts for |x| < 2^62. Thread-safe.
void SinCos(double x, double* s, double* c);

// Returns ln(x) for finite x > 0 (NaN for x <= 0 or NaN, +inf for +inf). Relative error
// below ~3e-16; bit-identical across hosts. Thread-safe.
double DetLog(double x);

// Returns e^x (0 below about -745, +inf above about 709.78). Relative error below ~3e-16;
// bit-identical across hosts. Thread-safe.
double DetExp(double x);

}  // namespace dpw
