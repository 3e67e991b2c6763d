#include "coordinator/spec/sobol.h"

#include "common/rng.h"

namespace dpw {
namespace {

// One row of Joe and Kuo's table: the degree s of the primitive polynomial, its inner
// coefficients a (bits a_1 … a_{s−1}, most significant first) and the initial direction
// numbers m_1 … m_s.
struct DirectionRow {
  int s;
  uint32_t a;
  uint32_t m[8];
};

// Dimensions 2 … 32 of new-joe-kuo-6.21201 (dimension 1 is van der Corput's sequence).
constexpr DirectionRow kJoeKuo[kSobolMaxDims - 1] = {
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
    {7, 7, {1, 1, 3, 13, 7, 35, 63}},
    {7, 8, {1, 3, 5, 9, 1, 25, 53}},
    {7, 14, {1, 3, 1, 13, 9, 35, 107}},
    {7, 19, {1, 3, 1, 5, 27, 61, 31}},
    {7, 21, {1, 1, 5, 11, 19, 41, 61}},
    {7, 28, {1, 3, 5, 3, 3, 13, 69}},
    {7, 31, {1, 1, 7, 13, 1, 19, 1}},
    {7, 32, {1, 3, 7, 5, 13, 19, 59}},
    {7, 37, {1, 1, 3, 9, 25, 29, 41}},
    {7, 41, {1, 3, 5, 13, 23, 1, 55}},
    {7, 42, {1, 3, 7, 3, 13, 59, 17}},
};

constexpr int kBits = 32;

// Returns the 32 direction numbers v_1 … v_32 (as binary fractions · 2^32) of dimension
// `dim` (0-based), by Bratley and Fox's recurrence
// v_k = a_1 v_{k−1} ⊕ … ⊕ a_{s−1} v_{k−s+1} ⊕ v_{k−s} ⊕ (v_{k−s} >> s).
std::vector<uint32_t> Directions(int dim) {
  std::vector<uint32_t> v(kBits);
  if (dim == 0) {
    for (int k = 0; k < kBits; ++k) v[k] = 1u << (kBits - 1 - k);
    return v;
  }
  const DirectionRow& row = kJoeKuo[dim - 1];
  for (int k = 0; k < kBits; ++k) {
    if (k < row.s) {
      v[k] = row.m[k] << (kBits - 1 - k);
      continue;
    }
    uint32_t x = v[k - row.s] ^ (v[k - row.s] >> row.s);
    for (int j = 1; j < row.s; ++j)
      if ((row.a >> (row.s - 1 - j)) & 1u) x ^= v[k - j];
    v[k] = x;
  }
  return v;
}

// Returns a hash of `node` under `key` (a bijection of `node` for each key).
uint64_t Hash(uint64_t key, uint64_t node) { return SplitMix64(key ^ SplitMix64(node)); }

// Returns `x` (a 32-digit binary fraction) under the nested uniform scramble with `key`:
// digit d (most significant first) is flipped by a random bit of the tree node named by
// the d digits above it, so equal prefixes stay equal and every subinterval is permuted.
// The 21 digits below the 32nd come from the node of all 32, as deeper levels would.
uint64_t OwenScramble(uint32_t x, uint64_t key) {
  uint32_t out = 0;
  for (int d = 0; d < kBits; ++d) {
    // The node at depth d: a leading 1 above the first d digits of x.
    const uint64_t prefix = d == 0 ? 0 : static_cast<uint64_t>(x >> (kBits - d));
    const uint64_t node = (uint64_t{1} << d) | prefix;
    const uint32_t flip = static_cast<uint32_t>(Hash(key, node) >> 63);
    out |= (((x >> (kBits - 1 - d)) & 1u) ^ flip) << (kBits - 1 - d);
  }
  const uint64_t tail = Hash(key, (uint64_t{1} << kBits) | x) >> (64 - 21);
  return (static_cast<uint64_t>(out) << 21) | tail;
}

}  // namespace

SobolSequence::SobolSequence(int dims, bool scramble, uint64_t seed)
    : dims_(dims < 1               ? 1
            : dims > kSobolMaxDims ? kSobolMaxDims
                                   : dims),
      scramble_(scramble) {
  Rng rng(SplitMix64(seed));
  for (int d = 0; d < dims_; ++d) {
    directions_.push_back(Directions(d));
    keys_.push_back(rng.NextU64());
  }
}

uint32_t SobolSequence::RawBits(uint32_t index, int dim) const {
  const uint32_t gray = index ^ (index >> 1);
  const std::vector<uint32_t>& v = directions_[static_cast<size_t>(dim)];
  uint32_t x = 0;
  for (int k = 0; k < kBits; ++k)
    if ((gray >> k) & 1u) x ^= v[k];
  return x;
}

std::vector<double> SobolSequence::Point(uint32_t index) const {
  std::vector<double> p(static_cast<size_t>(dims_));
  for (int d = 0; d < dims_; ++d) {
    const uint32_t x = RawBits(index, d);
    p[d] = scramble_ ? static_cast<double>(OwenScramble(x, keys_[d])) * 0x1.0p-53
                     : static_cast<double>(x) * 0x1.0p-32;
  }
  return p;
}

}  // namespace dpw
