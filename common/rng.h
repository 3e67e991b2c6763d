// Random number streams with a specified sequence on every platform (docs/design.md §6).
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "common/status.h"

namespace dpw {

// The independent streams derived from one job seed.
enum class RngStream : uint64_t {
  kLearner = 1,     // initial states/actions, action widening, greedy tie-breaks
  kDynamics = 2,    // env transition noise during learning episodes
  kPlacement = 3,   // env start placements during learning episodes
  kEvaluation = 4,  // everything random in evaluation episodes (placements, noise, ties)
};

// Returns the SplitMix64 finaliser of `x` (Steele, Lea, Flood 2014); a bijection on 64 bits.
uint64_t SplitMix64(uint64_t x);

// Returns the 64-bit seed of `stream` for job seed `job_seed`:
// SplitMix64(SplitMix64(job_seed) ^ SplitMix64(0x9E3779B97F4A7C15 * stream)).
uint64_t DeriveSeed(uint64_t job_seed, RngStream stream);

// The exact state of an Rng's engine: std::mt19937_64's 312 state words and the position
// of the next word to temper, as libstdc++ keeps them (index 312: the block is used up and
// the next draw twists). Value type.
struct RngState {
  static constexpr size_t kWords = 312;
  std::array<uint64_t, kWords> words{};
  uint32_t index = 0;  // <= kWords
};

// A random source whose output is fully specified: std::mt19937_64 seeded with one
// 64-bit value, and our own conversions (never std::uniform_*_distribution).
// Value type; not thread-safe.
class Rng {
 public:
  // Seeds the engine with `seed`.
  explicit Rng(uint64_t seed) : engine_(seed) {}
  // Returns the stream `stream` of job seed `job_seed`.
  static Rng ForStream(uint64_t job_seed, RngStream stream) {
    return Rng(DeriveSeed(job_seed, stream));
  }

  // Returns the next raw 64-bit output.
  uint64_t NextU64() { return engine_(); }
  // Returns a double uniform on [0, 1): the top 53 bits times 2^-53.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Returns a double uniform on [lo, hi): lo + (hi - lo) * Uniform01().
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Returns an integer uniform on [0, n), n >= 1, by rejection (no modulo bias).
  uint64_t UniformIndex(uint64_t n);

  // Returns the engine's exact state (for checkpoints); the stream continues unchanged.
  RngState state() const;
  // Returns the Rng whose next draws continue from `state` exactly, or an error for an
  // index beyond RngState::kWords.
  static StatusOr<Rng> FromState(const RngState& state);

 private:
  std::mt19937_64 engine_;
};

}  // namespace dpw
