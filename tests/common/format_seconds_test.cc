#include "common/format_seconds.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dpw {
namespace {

TEST(FormatSecondsTest, UnitsAndPrecision) {
  EXPECT_EQ(FormatSeconds(0), "0 s");
  EXPECT_EQ(FormatSeconds(0.2), "0.2 s");
  EXPECT_EQ(FormatSeconds(0.25), "0.25 s");
  EXPECT_EQ(FormatSeconds(0.0153), "15.3 ms");
  EXPECT_EQ(FormatSeconds(0.09996), "0.1 s");
  EXPECT_EQ(FormatSeconds(0.00025), "250 µs");
  EXPECT_EQ(FormatSeconds(0.0009999), "1 ms");
  EXPECT_EQ(FormatSeconds(1), "1 s");
  EXPECT_EQ(FormatSeconds(1.5), "1.5 s");
  EXPECT_EQ(FormatSeconds(12.5), "12.5 s");
  EXPECT_EQ(FormatSeconds(12.53), "12.5 s");
  EXPECT_EQ(FormatSeconds(59.96), "1 min");
  EXPECT_EQ(FormatSeconds(60), "1 min");
  EXPECT_EQ(FormatSeconds(75), "1 min 15 s");
  EXPECT_EQ(FormatSeconds(3599.7), "1 h");
  EXPECT_EQ(FormatSeconds(3725), "1 h 2 min");
  EXPECT_EQ(FormatSeconds(604800), "7 d");
  EXPECT_EQ(FormatSeconds(90000), "1 d 1 h");
  EXPECT_EQ(FormatSeconds(-0.2), "-0.2 s");
  EXPECT_EQ(FormatSeconds(NAN), "? s");
}

}  // namespace
}  // namespace dpw
