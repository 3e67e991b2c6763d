// Helpers shared by the fuzz targets: a failed invariant aborts (libFuzzer saves the input).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace dpw::fuzz {

// Aborts with `what` when `ok` is false.
inline void Check(bool ok, const char* what, const std::string& detail = "") {
  if (ok) return;
  std::fprintf(stderr, "fuzz invariant broken: %s %s\n", what, detail.c_str());
  std::abort();
}

// Aborts unless `msg` is a message fit for a terminal: one line, no control characters,
// at most `max_bytes` long (user input in it is quoted and cut).
inline void CheckMessage(const std::string& msg, size_t max_bytes = 1200) {
  Check(msg.size() <= max_bytes, "message too long:", msg.substr(0, 200));
  for (const char ch : msg) {
    const auto c = static_cast<unsigned char>(ch);
    Check(c >= 0x20 && c != 0x7f, "control character in message:", msg.substr(0, 200));
  }
}

}  // namespace dpw::fuzz
