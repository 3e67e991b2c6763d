#include "common/quote.h"

#include <cstdint>

namespace dpw {
namespace {

// Returns the length of the valid UTF-8 sequence at s[i] of a printable code point
// (>= U+00A0), or 0 when the bytes there are not one.
size_t PrintableUtf8Length(std::string_view s, size_t i) {
  const auto b = [&](size_t k) { return static_cast<uint8_t>(s[i + k]); };
  const uint8_t c = b(0);
  size_t n = 0;
  uint32_t cp = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
    cp = c & 0x1F;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    cp = c & 0x0F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    cp = c & 0x07;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((b(k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(k) & 0x3F);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  const bool invalid = overlong || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF);
  return invalid || cp < 0xA0 ? 0 : n;
}

// Appends `text` escaped to *out (\' too when `in_quotes`), at most `max_chars`
// characters of it; returns true iff it was cut.
bool AppendEscaped(std::string_view text, size_t max_chars, bool in_quotes, std::string* out) {
  static const char kHex[] = "0123456789abcdef";
  size_t shown = 0, i = 0;
  while (i < text.size() && shown < max_chars) {
    const auto c = static_cast<uint8_t>(text[i]);
    ++shown;
    if (c >= 0x20 && c < 0x7F) {
      if (c == '\\' || (in_quotes && c == '\'')) *out += '\\';
      *out += static_cast<char>(c);
      ++i;
    } else if (c == '\n' || c == '\r' || c == '\t') {
      *out += c == '\n' ? "\\n" : c == '\r' ? "\\r" : "\\t";
      ++i;
    } else if (const size_t n = c >= 0x80 ? PrintableUtf8Length(text, i) : 0; n > 0) {
      out->append(text.substr(i, n));
      i += n;
    } else {
      *out += "\\x";
      *out += kHex[c >> 4];
      *out += kHex[c & 0xF];
      ++i;
    }
  }
  if (i == text.size()) return false;
  *out += "\u2026";
  return true;
}

}  // namespace

std::string Quote(std::string_view text, size_t max_chars) {
  std::string out = "'";
  const bool cut = AppendEscaped(text, max_chars, true, &out);
  out += "'";
  if (cut) out += " (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string Escape(std::string_view text, size_t max_chars) {
  std::string out;
  AppendEscaped(text, max_chars, false, &out);
  return out;
}

std::string KeyText(std::string_view key) {
  bool plain = !key.empty() && key.size() <= kQuoteMaxChars;
  for (const char ch : key)
    plain = plain && ((ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                      (ch >= '0' && ch <= '9') || ch == '_' || ch == '.' || ch == '-');
  return plain ? std::string(key) : Quote(key);
}

}  // namespace dpw
