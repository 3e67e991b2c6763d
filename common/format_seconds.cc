#include "common/format_seconds.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace dpw {
namespace {

// Returns `v` with 3 significant digits and `unit`, e.g. "15.3 ms".
std::string Significant(double v, const char* unit) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3g %s", v, unit);
  return b;
}

// Returns "<a> <ua>" followed by " <b> <ub>" when b > 0.
std::string TwoParts(long long a, const char* ua, long long b, const char* ub) {
  std::string s = std::to_string(a) + " " + ua;
  if (b > 0) s += " " + std::to_string(b) + " " + ub;
  return s;
}

// Returns `v` rounded to 3 significant digits.
double Rounded(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return std::strtod(b, nullptr);
}

}  // namespace

std::string FormatSeconds(double seconds) {
  if (std::isnan(seconds)) return "? s";
  if (seconds < 0) return "-" + FormatSeconds(-seconds);
  if (std::isinf(seconds)) return "inf s";
  if (seconds == 0) return "0 s";
  if (seconds < 1e-3) {
    // 3 significant digits of µs that round to 1000 are 1 ms.
    if (Rounded(seconds * 1e6) < 1000) return Significant(seconds * 1e6, "µs");
    seconds = 1e-3;
  }
  if (seconds < 0.1) {
    if (Rounded(seconds * 1e3) < 100) return Significant(seconds * 1e3, "ms");
    seconds = 0.1;
  }
  if (seconds < 60 && Rounded(seconds) < 60) return Significant(seconds, "s");
  if (seconds < 3600 - 0.5) {
    const long long total = std::llround(seconds);
    return TwoParts(total / 60, "min", total % 60, "s");
  }
  if (seconds < 86400 - 30) {
    const long long minutes = std::llround(seconds / 60);
    return TwoParts(minutes / 60, "h", minutes % 60, "min");
  }
  const long long hours = std::llround(seconds / 3600);
  return TwoParts(hours / 24, "d", hours % 24, "h");
}

std::string FormatClock(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace dpw
