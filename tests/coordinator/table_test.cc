// The one table writer: the same rows and values in the text table, CSV and JSON; text-
// and data-only columns; the streaming writer.
#include "coordinator/analysis/table.h"

#include <gtest/gtest.h>
#include <stdio.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

namespace dpw {
namespace {

std::string Write(const Table& t, ReportFormat format) {
  char* buf = nullptr;
  size_t size = 0;
  FILE* f = open_memstream(&buf, &size);
  Status s = WriteTable(t, format, f);
  std::fclose(f);
  std::string out(buf, size);
  free(buf);
  EXPECT_TRUE(s.ok()) << s.message();
  return out;
}

Table Sample() {
  using F = TableColumn::Forms;
  Table t;
  t.notes = {"sweep s: a note"};
  t.columns = {{"variant"},
               {"lambda"},
               {"n", F::kAll, "", true},
               {"mean", F::kAll, "", true, 2},
               {"sd", F::kDataOnly},
               {"shown", F::kTextOnly, "mean ± ci"},
               {"verdict"}};
  t.rows = {
      {std::string("plain"), 0.3333333333333333, int64_t{20}, 810.9012, 1.5,
       std::string("810.90 ± 3"), std::string("λ=0.33 better, \"really\"")},
      {std::string("hole"), 0.0, int64_t{3}, -67.75, std::nan(""), std::string("-"), TableValue()}};
  t.rows_name = "pairs";
  t.meta = {{"sweep", "s"}, {"last", 20}};
  return t;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> f;
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      f.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

TEST(Table, TheThreeFormsHoldTheSameValues) {
  const Table t = Sample();
  const std::string csv = Write(t, ReportFormat::kCsv);
  std::istringstream lines(csv);
  std::string header, r0, r1, extra;
  std::getline(lines, header);
  std::getline(lines, r0);
  std::getline(lines, r1);
  EXPECT_FALSE(std::getline(lines, extra));
  EXPECT_EQ(header, "variant,lambda,n,mean,sd,verdict");  // no text-only column
  const auto f0 = SplitCsv(r0), f1 = SplitCsv(r1);
  ASSERT_EQ(f0.size(), 6u);
  ASSERT_EQ(f1.size(), 6u);
  EXPECT_EQ(f0[0], "plain");
  EXPECT_EQ(std::stod(f0[1]), 0.3333333333333333);  // round trip
  EXPECT_EQ(f0[2], "20");
  EXPECT_EQ(std::stod(f0[3]), 810.9012);
  EXPECT_EQ(f0[5], "λ=0.33 better, \"really\"");
  EXPECT_EQ(f1[4], "");  // NaN
  EXPECT_EQ(f1[5], "");  // empty

  const auto json = nlohmann::json::parse(Write(t, ReportFormat::kJson));
  EXPECT_EQ(json["sweep"], "s");
  EXPECT_EQ(json["last"], 20);
  ASSERT_EQ(json["pairs"].size(), 2u);
  const auto& j0 = json["pairs"][0];
  EXPECT_EQ(j0.size(), 6u);
  EXPECT_EQ(j0["variant"], f0[0]);
  EXPECT_EQ(j0["lambda"].get<double>(), std::stod(f0[1]));
  EXPECT_EQ(j0["n"].get<int64_t>(), 20);
  EXPECT_EQ(j0["mean"].get<double>(), std::stod(f0[3]));
  EXPECT_EQ(j0["sd"].get<double>(), std::stod(f0[4]));
  EXPECT_EQ(j0["verdict"], f0[5]);
  EXPECT_TRUE(json["pairs"][1]["sd"].is_null());
  EXPECT_TRUE(json["pairs"][1]["verdict"].is_null());

  const std::string text = Write(t, ReportFormat::kTable);
  EXPECT_EQ(text,
            "sweep s: a note\n"
            "variant  lambda   n    mean  mean ± ci   verdict\n"
            "plain    0.3333  20  810.90  810.90 ± 3  λ=0.33 better, \"really\"\n"
            "hole     0        3  -67.75  -\n");
}

TEST(Table, ABareArrayAndAnEmptyTable) {
  Table t = Sample();
  t.rows_name.clear();
  const auto arr = nlohmann::json::parse(Write(t, ReportFormat::kJson));
  ASSERT_TRUE(arr.is_array());
  EXPECT_EQ(arr.size(), 2u);
  t.rows.clear();
  EXPECT_EQ(nlohmann::json::parse(Write(t, ReportFormat::kJson)), nlohmann::json::array());
  EXPECT_EQ(Write(t, ReportFormat::kCsv), "variant,lambda,n,mean,sd,verdict\n");
  t.empty_note = "(nothing yet)";
  EXPECT_NE(Write(t, ReportFormat::kTable).find("\n(nothing yet)\n"), std::string::npos);
  t.rows_name = "cells";
  const auto obj = nlohmann::json::parse(Write(t, ReportFormat::kJson));
  EXPECT_EQ(obj["cells"], nlohmann::json::array());
}

TEST(Table, TheStreamWriterWritesWhatTheTableWriterWrites) {
  const Table t = Sample();
  for (ReportFormat f : {ReportFormat::kCsv, ReportFormat::kJson}) {
    char* buf = nullptr;
    size_t size = 0;
    FILE* out = open_memstream(&buf, &size);
    TableStreamWriter w(t, f, out);
    ASSERT_TRUE(w.Begin().ok());
    for (const auto& r : t.rows) ASSERT_TRUE(w.Row(r).ok());
    ASSERT_TRUE(w.End().ok());
    std::fclose(out);
    EXPECT_EQ(std::string(buf, size), Write(t, f));
    free(buf);
  }
}

}  // namespace
}  // namespace dpw
