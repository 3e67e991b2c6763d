// Filling generated DDS sample types from fuzz bytes, within the IDL's bounds.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

namespace dpw::fuzz {

// Fills the bounded string `out` (capacity N, NUL included) with up to N - 1 bytes of any
// value, or with `likely` when the provider says so.
template <size_t N>
void FillString(FuzzedDataProvider& p, char (&out)[N], const std::string& likely = "") {
  std::string s = !likely.empty() && p.ConsumeBool() ? likely : p.ConsumeRandomLengthString(N - 1);
  s.resize(std::min(s.size(), N - 1));
  std::memcpy(out, s.data(), s.size());
  out[s.size()] = '\0';
}

// Stores `v` in enum field *e as a hostile writer could, in range or not (a store through
// the enum type would be undefined for values outside it).
template <typename E>
void SetRawEnum(E* e, uint32_t v) {
  static_assert(sizeof(E) == sizeof(uint32_t), "IDL enums are 32-bit");
  std::memcpy(e, &v, sizeof v);
}

// Returns the value stored in enum field `e`.
template <typename E>
uint32_t RawEnumOf(const E& e) {
  uint32_t v;
  std::memcpy(&v, &e, sizeof v);
  return v;
}

}  // namespace dpw::fuzz
