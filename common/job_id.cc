#include "common/job_id.h"

#include <cstdint>
#include <cstdio>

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

using U128 = unsigned __int128;
const U128 kFnvOffset = (U128{0x6c62272e07bb0142} << 64) | U128{0x62b821756295c58d};
const U128 kFnvPrime = (U128{1} << 88) | U128{0x13b};

// Returns the FNV-1a state `h` advanced over `data`.
U128 FnvUpdate(U128 h, std::string_view data) {
  for (const char ch : data) {
    h ^= static_cast<unsigned char>(ch);
    h *= kFnvPrime;
  }
  return h;
}

// Returns `h` as 32 lowercase hex digits.
std::string Hex(U128 h) {
  std::string hex(32, '0');
  for (int i = 31; i >= 0; --i, h >>= 4) hex[i] = kHexLower[static_cast<unsigned>(h & 0xf)];
  return hex;
}

}  // namespace

CellJobIds::CellJobIds(const Job& job) {
  std::string head;
  AppendLine("task", Escape(job.task), &head);
  after_task_ = FnvUpdate(kFnvOffset, head);
  AppendLine("episodes", std::to_string(job.episodes), &tail_);
  for (const auto& [name, value] : job.params.values())
    AppendLine(Escape(name), Escape(ParamValueToString(value)), &tail_);
}

std::string CellJobIds::Id(uint64_t seed) const {
  char line[32];
  const int n =
      std::snprintf(line, sizeof line, "seed=%llu\n", static_cast<unsigned long long>(seed));
  return Hex(
      FnvUpdate(FnvUpdate(after_task_, std::string_view(line, static_cast<size_t>(n))), tail_));
}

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

std::string Fnv1a128Hex(std::string_view data) { return Hex(FnvUpdate(kFnvOffset, data)); }

}  // namespace dpw
