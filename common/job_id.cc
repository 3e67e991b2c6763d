#include "common/job_id.h"

#include <cstdint>

namespace dpw {
namespace {

constexpr char kHexLower[] = "0123456789abcdef";
constexpr char kHexUpper[] = "0123456789ABCDEF";

// Returns `s` with '%', '=' and control bytes written as %XX.
std::string Escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto b = static_cast<unsigned char>(ch);
    if (b == '%' || b == '=' || b < 0x20 || b == 0x7f) {
      out += '%';
      out += kHexUpper[b >> 4];
      out += kHexUpper[b & 0xf];
    } else {
      out += ch;
    }
  }
  return out;
}

// Appends the line "<key>=<value>\n" to `out`; both already escaped.
void AppendLine(const std::string& key, const std::string& value, std::string* out) {
  *out += key;
  *out += '=';
  *out += value;
  *out += '\n';
}

}  // namespace

std::string CanonicalJobEncoding(const Job& job) {
  std::string out;
  AppendLine("task", Escape(job.task), &out);
  AppendLine("seed", std::to_string(job.seed), &out);
  AppendLine("episodes", std::to_string(job.episodes), &out);
  for (const auto& [name, value] : job.params.values())
    AppendLine(Escape(name), Escape(ParamValueToString(value)), &out);
  return out;
}

std::string JobId(const Job& job) { return Fnv1a128Hex(CanonicalJobEncoding(job)); }

std::string Fnv1a128Hex(std::string_view data) {
  using U128 = unsigned __int128;
  const U128 kOffset = (U128{0x6c62272e07bb0142} << 64) | U128{0x62b821756295c58d};
  const U128 kPrime = (U128{1} << 88) | U128{0x13b};
  U128 h = kOffset;
  for (const char ch : data) {
    h ^= static_cast<unsigned char>(ch);
    h *= kPrime;
  }
  std::string hex(32, '0');
  for (int i = 31; i >= 0; --i, h >>= 4) hex[i] = kHexLower[static_cast<unsigned>(h & 0xf)];
  return hex;
}

}  // namespace dpw
