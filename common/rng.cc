#include "common/rng.h"

#include <charconv>
#include <sstream>
#include <string>

// RngState is libstdc++'s view of std::mt19937_64 (the words, then the index); another
// standard library writes another text and needs its own conversion.
#if !defined(__GLIBCXX__)
#error "common/rng.cc: RngState assumes libstdc++'s std::mt19937_64 stream format"
#endif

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

// The state goes through the engine's stream operators, the only portable access to it:
// libstdc++ writes the 312 words and then the index, in decimal, separated by spaces.
// Our side of the text uses to_chars/from_chars (the streams' number parsing is slow).
RngState Rng::state() const {
  std::ostringstream out;
  out << engine_;
  const std::string text = out.str();
  const char* p = text.data();
  const char* end = p + text.size();
  RngState st;
  auto next = [&](auto* v) {
    while (p < end && *p == ' ') ++p;
    p = std::from_chars(p, end, *v).ptr;
  };
  for (auto& w : st.words) next(&w);
  next(&st.index);
  return st;
}

StatusOr<Rng> Rng::FromState(const RngState& st) {
  if (st.index > RngState::kWords)
    return Status::Corruption("rng state: index " + std::to_string(st.index) + " > 312");
  std::string text(21 * (RngState::kWords + 1), ' ');
  char* p = text.data();
  char* end = p + text.size();
  for (uint64_t w : st.words) {
    p = std::to_chars(p, end, w).ptr;
    *p++ = ' ';
  }
  p = std::to_chars(p, end, st.index).ptr;
  text.resize(static_cast<size_t>(p - text.data()));
  std::istringstream in(text);
  Rng rng(0);
  in >> rng.engine_;
  if (in.fail()) return Status::Internal("rng state: the engine rejected the state");
  return rng;
}

}  // namespace dpw
