// Quoting of user input in messages: short, one line, no control characters.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace dpw {

// The most characters of the input that Quote shows.
inline constexpr size_t kQuoteMaxChars = 80;

// Returns `text` in single quotes for a one-line message: \n, \r, \t, \\ and \' escaped,
// other control characters, C1 controls and bytes that are not valid UTF-8 as \xNN;
// when more than `max_chars` characters, cut there with "…" and the full length in bytes
// after the quotes, e.g. 'aaaa…' (10485760 bytes). Thread-safe.
std::string Quote(std::string_view text, size_t max_chars = kQuoteMaxChars);

// Returns `text` escaped and cut as Quote does, without the quotes.
std::string Escape(std::string_view text, size_t max_chars = kQuoteMaxChars);

// Returns `key` as it is when it is 1..kQuoteMaxChars characters of [A-Za-z0-9_.-], else
// Quote(key): for names of keys and parameters in messages.
std::string KeyText(std::string_view key);

}  // namespace dpw
