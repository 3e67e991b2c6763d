// One table value per report (results, compare, trend, export) and the one writer of its
// three forms: an aligned text table for people, CSV and JSON for scripts. Every form has
// the same rows; columns may be marked for the text table only (a composite "mean ± ci"
// column) or for the data forms only (every number of a comparison).
#pragma once

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "common/param.h"
#include "common/status.h"
#include "coordinator/analysis/report_format.h"

namespace dpw {

// One value of a table: empty (NULL in JSON, "" in CSV), an integer, a real or text.
using TableValue = std::variant<std::monostate, int64_t, double, std::string>;

// Returns a parameter value as a table value (of the same kind).
TableValue ToTableValue(const ParamValue& v);

// One column: its name (the CSV header and JSON key), the forms it is in, and how the
// text table shows it. Value type.
struct TableColumn {
  enum class Forms { kAll, kTextOnly, kDataOnly };
  TableColumn(std::string name_, Forms forms_ = Forms::kAll, std::string heading_ = "",
              bool right_ = false, int decimals_ = -1)
      : name(std::move(name_)),
        forms(forms_),
        heading(std::move(heading_)),
        right(right_),
        decimals(decimals_) {}
  std::string name;
  Forms forms = Forms::kAll;
  std::string heading;  // the text table's heading ("" = name)
  bool right = false;   // the text table right-aligns it
  int decimals = -1;    // the text table shows reals with this many decimals (-1: %.4g)
};

// A report as one value: lines before the rows (text table only), the columns and the
// rows; JSON puts `meta`'s fields first and the rows, as objects, under `rows_name` (a bare
// array when `rows_name` is empty). Value type.
struct Table {
  std::vector<std::string> notes;  // text table: lines printed before it
  std::vector<TableColumn> columns;
  std::vector<std::vector<TableValue>> rows;  // each as long as `columns`
  nlohmann::json meta = nlohmann::json::object();
  std::string rows_name = "rows";
  std::string empty_note;  // text table: the line printed when there are no rows
};

// Writes `table` to `out` in `format`. The text table pads every column but the last to
// its widest value, two spaces apart. IoError when `out` fails.
Status WriteTable(const Table& table, ReportFormat format, std::FILE* out);

// Writes a table row by row as CSV or JSON without holding it (long exports): Begin, Row
// for each row, End. Not for the text table. Not copyable.
class TableStreamWriter {
 public:
  // `table` gives the columns, `meta` and `rows_name`; its rows are not written.
  TableStreamWriter(const Table& table, ReportFormat format, std::FILE* out);
  TableStreamWriter(const TableStreamWriter&) = delete;
  TableStreamWriter& operator=(const TableStreamWriter&) = delete;

  // Writes the CSV header or the JSON opening.
  Status Begin();
  // Writes one row (as long as the columns).
  Status Row(const std::vector<TableValue>& row);
  // Writes the JSON closing (nothing for CSV).
  Status End();

 private:
  const Table& table_;
  ReportFormat format_;
  std::FILE* out_;
  std::vector<size_t> cols_;  // the data columns
  bool first_ = true;
  std::string line_;
};

}  // namespace dpw
