// The output formats of the coordinator's reports.
#pragma once

namespace dpw {

// Output formats of `results`, `compare` and `export`.
enum class ReportFormat { kTable, kCsv, kJson };

}  // namespace dpw
