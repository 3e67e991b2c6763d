#include "common/rng.h"

namespace dpw {

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

uint64_t DeriveSeed(uint64_t job_seed, RngStream stream) {
  return SplitMix64(SplitMix64(job_seed) ^
                    SplitMix64(0x9E3779B97F4A7C15ULL * static_cast<uint64_t>(stream)));
}

uint64_t Rng::UniformIndex(uint64_t n) {
  if (n <= 1) return 0;
  // Largest multiple of n representable: accept draws below it.
  const uint64_t limit = UINT64_MAX - (UINT64_MAX % n);
  uint64_t x;
  do {
    x = engine_();
  } while (x >= limit);
  return x % n;
}

}  // namespace dpw
