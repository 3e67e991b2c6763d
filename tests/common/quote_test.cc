#include "common/quote.h"

#include <gtest/gtest.h>

#include <string>

namespace dpw {
namespace {

TEST(Quote, ShortPrintableTextAsIs) {
  EXPECT_EQ(Quote("holes"), "'holes'");
  EXPECT_EQ(Quote(""), "''");
  EXPECT_EQ(Quote("λ = 0.5"), "'λ = 0.5'");  // printable UTF-8 kept
}

TEST(Quote, ControlCharactersEscaped) {
  EXPECT_EQ(Quote("a\nb\tc\rd"), "'a\\nb\\tc\\rd'");
  EXPECT_EQ(Quote(std::string("\x1b[31m\x7f\0", 7)), "'\\x1b[31m\\x7f\\x00'");
  EXPECT_EQ(Quote("it's a \\"), "'it\\'s a \\\\'");
  EXPECT_EQ(Quote("\xc2\x9b"), "'\\xc2\\x9b'");  // U+009B, a C1 control (CSI)
  EXPECT_EQ(Quote("\xff\xfe"), "'\\xff\\xfe'");  // not UTF-8
  EXPECT_EQ(Quote("\xe2\x82"), "'\\xe2\\x82'");  // cut sequence
}

TEST(Quote, LongTextCutWithItsLength) {
  const std::string q = Quote(std::string(10485760, 'v'));
  EXPECT_EQ(q, "'" + std::string(80, 'v') + "\u2026' (10485760 bytes)");
  EXPECT_EQ(Quote(std::string(80, 'v')), "'" + std::string(80, 'v') + "'");
  EXPECT_EQ(Quote("abcdef", 3), "'abc\u2026' (6 bytes)");
}

TEST(Quote, EscapeAndKeyText) {
  EXPECT_EQ(Escape("it's\n"), "it's\\n");
  EXPECT_EQ(KeyText("lambda_action"), "lambda_action");
  EXPECT_EQ(KeyText("a b"), "'a b'");
  EXPECT_EQ(KeyText(""), "''");
  EXPECT_EQ(KeyText(std::string(81, 'k')), "'" + std::string(80, 'k') + "\u2026' (81 bytes)");
}

}  // namespace
}  // namespace dpw
