// Small text helpers shared by the coordinator's reports (results, compare, plot): number
// and cell-value formatting, CSV quoting, JSON values, writing all of a string.
#pragma once

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "common/param.h"
#include "common/status.h"

namespace dpw {

// Returns "%.4g" of `v` (0.3333333333333333 → "0.3333"), for λ and other cell values.
std::string ShortNumber(double v);
// Returns a cell value as text: reals as ShortNumber, the rest as ParamValueToString.
std::string CellValueText(const ParamValue& v);
// Returns `cell`'s value of `key` as CellValueText, or "" when the cell has no such key.
std::string CellValueText(const std::map<std::string, ParamValue>& cell, const std::string& key);
// Returns the shortest text that reads back as `v` exactly; "" for NaN.
std::string RoundTripNumber(double v);
// Returns `v` as a JSON number or string.
nlohmann::json ParamJson(const ParamValue& v);
// Returns `cell` as a JSON object of its values (ParamJson).
nlohmann::json CellJson(const std::map<std::string, ParamValue>& cell);
// Returns `v` as a JSON number, or null when it is not finite.
nlohmann::json JsonNumber(double v);
// Returns `s` as one CSV field (quoted, quotes doubled, when it holds , " or a newline).
std::string CsvField(const std::string& s);
// Writes all of `s` to `out`; IoError when it cannot.
Status WriteAll(std::FILE* out, const std::string& s);

}  // namespace dpw
