#include "coordinator/analysis/table.h"

#include <algorithm>
#include <cmath>

#include "coordinator/analysis/text_format.h"

namespace dpw {
namespace {

bool InData(const TableColumn& c) { return c.forms != TableColumn::Forms::kTextOnly; }
bool InText(const TableColumn& c) { return c.forms != TableColumn::Forms::kDataOnly; }

std::string CsvText(const TableValue& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) return std::isfinite(*d) ? RoundTripNumber(*d) : "";
  if (const auto* s = std::get_if<std::string>(&v)) return CsvField(*s);
  return "";
}

nlohmann::json JsonValue(const TableValue& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) return JsonNumber(*d);
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return nullptr;
}

std::string Text(const TableValue& v, const TableColumn& c) {
  if (const auto* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) {
    if (std::isnan(*d)) return "";
    if (c.decimals < 0) return ShortNumber(*d);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", c.decimals, *d);
    return buf;
  }
  if (const auto* s = std::get_if<std::string>(&v)) return *s;
  return "";
}

// Display width: UTF-8 code points (λ, ±), not bytes.
size_t Width(const std::string& s) {
  size_t n = 0;
  for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
  return n;
}

std::string CsvLine(const std::vector<size_t>& cols, const std::vector<TableValue>& row) {
  std::string line;
  for (size_t k = 0; k < cols.size(); ++k) {
    if (k > 0) line += ',';
    line += CsvText(row[cols[k]]);
  }
  return line + "\n";
}

nlohmann::json JsonRow(const Table& t, const std::vector<size_t>& cols,
                       const std::vector<TableValue>& row) {
  nlohmann::json o = nlohmann::json::object();
  for (size_t c : cols) o[t.columns[c].name] = JsonValue(row[c]);
  return o;
}

std::vector<size_t> DataColumns(const Table& t) {
  std::vector<size_t> cols;
  for (size_t i = 0; i < t.columns.size(); ++i)
    if (InData(t.columns[i])) cols.push_back(i);
  return cols;
}

std::string CsvHeader(const Table& t, const std::vector<size_t>& cols) {
  std::string line;
  for (size_t k = 0; k < cols.size(); ++k) {
    if (k > 0) line += ',';
    line += CsvField(t.columns[cols[k]].name);
  }
  return line + "\n";
}

std::string TextTable(const Table& t) {
  std::string text;
  for (const auto& n : t.notes) text += n + "\n";
  std::vector<size_t> cols;
  for (size_t i = 0; i < t.columns.size(); ++i)
    if (InText(t.columns[i])) cols.push_back(i);
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head;
  for (size_t c : cols)
    head.push_back(t.columns[c].heading.empty() ? t.columns[c].name : t.columns[c].heading);
  std::vector<size_t> width;
  for (const auto& h : head) width.push_back(Width(h));
  for (const auto& row : t.rows) {
    std::vector<std::string> r;
    for (size_t k = 0; k < cols.size(); ++k) {
      r.push_back(Text(row[cols[k]], t.columns[cols[k]]));
      width[k] = std::max(width[k], Width(r.back()));
    }
    cells.push_back(std::move(r));
  }
  auto line = [&](const std::vector<std::string>& r) {
    std::string l;
    for (size_t k = 0; k < r.size(); ++k) {
      if (k + 1 == r.size()) {
        l += t.columns[cols[k]].right ? std::string(width[k] - Width(r[k]), ' ') + r[k] : r[k];
        break;
      }
      const std::string pad(width[k] - Width(r[k]), ' ');
      l += t.columns[cols[k]].right ? pad + r[k] : r[k] + pad;
      l += "  ";
    }
    while (!l.empty() && l.back() == ' ') l.pop_back();
    return l + "\n";
  };
  text += line(head);
  for (const auto& r : cells) text += line(r);
  if (t.rows.empty() && !t.empty_note.empty()) text += t.empty_note + "\n";
  return text;
}

}  // namespace

TableValue ToTableValue(const ParamValue& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return *i;
  if (const auto* d = std::get_if<double>(&v)) return *d;
  return std::get<std::string>(v);
}

Status WriteTable(const Table& table, ReportFormat format, std::FILE* out) {
  if (format == ReportFormat::kTable) return WriteAll(out, TextTable(table));
  TableStreamWriter w(table, format, out);
  Status s = w.Begin();
  for (size_t i = 0; s.ok() && i < table.rows.size(); ++i) s = w.Row(table.rows[i]);
  return s.ok() ? w.End() : s;
}

TableStreamWriter::TableStreamWriter(const Table& table, ReportFormat format, std::FILE* out)
    : table_(table), format_(format), out_(out), cols_(DataColumns(table)) {}

Status TableStreamWriter::Begin() {
  if (format_ == ReportFormat::kCsv) return WriteAll(out_, CsvHeader(table_, cols_));
  if (table_.rows_name.empty()) return WriteAll(out_, "[");
  // The meta fields, then the rows' key: `{"a": 1, …, "rows": [`.
  std::string head = "{";
  bool any = false;
  for (const auto& [k, v] : table_.meta.items()) {
    head += (any ? ",\n " : "\n ") + nlohmann::json(k).dump() + ": " + v.dump();
    any = true;
  }
  head += (any ? ",\n " : "\n ") + nlohmann::json(table_.rows_name).dump() + ": [";
  return WriteAll(out_, head);
}

Status TableStreamWriter::Row(const std::vector<TableValue>& row) {
  if (format_ == ReportFormat::kCsv) return WriteAll(out_, CsvLine(cols_, row));
  line_ = (first_ ? "\n  " : ",\n  ") + JsonRow(table_, cols_, row).dump();
  first_ = false;
  return WriteAll(out_, line_);
}

Status TableStreamWriter::End() {
  if (format_ == ReportFormat::kCsv) return Status::Ok();
  std::string tail = first_ ? "]" : "\n ]";
  if (table_.rows_name.empty())
    tail = first_ ? "]\n" : "\n]\n";
  else
    tail += "\n}\n";
  return WriteAll(out_, tail);
}

}  // namespace dpw
