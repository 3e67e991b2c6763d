// Durations as text for people: a unit always, and as many digits as a person needs.
#pragma once

#include <string>

namespace dpw {

// Returns `seconds` as text: "0 s"; below 1 ms "250 µs"; below 0.1 s "15.3 ms"; below a
// minute 3 significant digits "0.2 s", "12.5 s"; below an hour "1 min 15 s"; below a day
// "1 h 2 min"; else "7 d 3 h" (each rounded to its smallest unit; zero parts left out);
// negative values with a leading "-", NaN as "? s". Thread-safe.
std::string FormatSeconds(double seconds);
// Returns "h:mm:ss" for `seconds`, or "?" when not finite or negative. Thread-safe.
std::string FormatClock(double seconds);

}  // namespace dpw
