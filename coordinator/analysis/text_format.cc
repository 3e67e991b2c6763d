#include "coordinator/analysis/text_format.h"

#include <charconv>
#include <cmath>

namespace dpw {

std::string ShortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string CellValueText(const ParamValue& v) {
  if (const auto* d = std::get_if<double>(&v)) return ShortNumber(*d);
  return ParamValueToString(v);
}

std::string CellValueText(const std::map<std::string, ParamValue>& cell, const std::string& key) {
  auto it = cell.find(key);
  return it == cell.end() ? std::string() : CellValueText(it->second);
}

std::string RoundTripNumber(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : "";
}

nlohmann::json ParamJson(const ParamValue& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) return *d;
  return std::get<std::string>(v);
}

nlohmann::json CellJson(const std::map<std::string, ParamValue>& cell) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : cell) j[k] = ParamJson(v);
  return j;
}

nlohmann::json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

Status WriteAll(std::FILE* out, const std::string& s) {
  if (std::fwrite(s.data(), 1, s.size(), out) != s.size())
    return Status::IoError("writing output failed");
  return Status::Ok();
}


}  // namespace dpw
