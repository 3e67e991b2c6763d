#include "common/curve.h"

#include <cstring>

namespace dpw {
namespace {

uint64_t Bits(double d) {
  if (std::isnan(d)) return 0x7ff8000000000000ULL;
  uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

}  // namespace

void CurveDigest::AddWord(uint64_t w) {
  for (int i = 0; i < 8; ++i) {
    h_ ^= (w >> (8 * i)) & 0xffU;
    h_ *= 0x100000001b3ULL;
  }
}

void CurveDigest::Add(const EpisodeStats& e) {
  AddWord(static_cast<uint64_t>(e.episode));
  AddWord(Bits(e.train_return));
  AddWord(Bits(e.test_return));
  AddWord(static_cast<uint64_t>(e.steps));
  AddWord(static_cast<uint64_t>(e.n_states));
  AddWord(static_cast<uint64_t>(e.n_actions));
}

uint64_t DigestOf(const std::vector<EpisodeStats>& curve) {
  CurveDigest d;
  for (const auto& e : curve) d.Add(e);
  return d.value();
}

}  // namespace dpw
