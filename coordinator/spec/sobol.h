// A scrambled Sobol sequence: Joe and Kuo's direction numbers (new-joe-kuo-6.21201, the
// first kSobolMaxDims dimensions), points in Gray-code order, optionally with Owen's
// nested uniform scrambling. Point i depends on i, the dimension count and the seed
// alone, so the first N points are a prefix of the first M > N; integer arithmetic only,
// so the points are bit-identical on every host.
#pragma once

#include <cstdint>
#include <vector>

namespace dpw {

// Dimensions the direction-number table covers.
inline constexpr int kSobolMaxDims = 32;

// The points of one Sobol sequence. Value type; thread-compatible.
class SobolSequence {
 public:
  // A sequence of `dims` (1..kSobolMaxDims) dimensions; unscrambled when !scramble, else
  // Owen-scrambled with keys drawn from Rng(SplitMix64(seed)) (common/rng.h).
  SobolSequence(int dims, bool scramble, uint64_t seed);

  // Returns the unscrambled coordinate `dim` (< dims) of point `index` (< 2^32) as a
  // 32-bit binary fraction (value / 2^32).
  uint32_t RawBits(uint32_t index, int dim) const;
  // Returns point `index` (< 2^32): `dims` values in [0, 1), each with 53 random-looking
  // bits when scrambled (the 32 scrambled digits, then 21 drawn from the scramble tree),
  // else exactly RawBits / 2^32.
  std::vector<double> Point(uint32_t index) const;
  // Returns the number of dimensions.
  int dims() const { return dims_; }

 private:
  int dims_;
  bool scramble_;
  std::vector<uint64_t> keys_;                     // one scramble key per dimension
  std::vector<std::vector<uint32_t>> directions_;  // [dim][bit 0..31], v_k << (32 − k)
};

}  // namespace dpw
