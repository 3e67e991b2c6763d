// Elementary functions with the same result bits on every host: plain IEEE-754 double
// arithmetic in a fixed order (the build forbids FMA contraction), no libm. For values
// that enter a job's curve, where libm's choice of code path per CPU could change the
// last bit (DESIGN §6).
#pragma once

namespace dpw {

// Sets *s = sin(x) and *c = cos(x). Error within ~2e-16 (absolute) for |x| <= 1e5;
// bit-identical across hosts for |x| < 2^62. Thread-safe.
void SinCos(double x, double* s, double* c);

}  // namespace dpw
