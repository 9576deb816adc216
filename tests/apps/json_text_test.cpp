// JSON string literals and numbers against hand-written expectations: escapes, well-formed UTF-8
// kept byte for byte, and every kind of ill-formed sequence (Unicode 15, Table 3-7) replaced,
// one U+FFFD per maximal subpart.
#include "apps/json_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace tide {
namespace {

TEST(JsonString, EscapesQuotesBackslashesAndControls) {
  EXPECT_EQ(json_string(""), "\"\"");
  EXPECT_EQ(json_string("a/b c.yaml"), "\"a/b c.yaml\"");
  EXPECT_EQ(json_string("q\"d\\e"), "\"q\\\"d\\\\e\"");
  EXPECT_EQ(json_string(std::string("t\tn\n\x01\x1f\x7f", 7)),
            "\"t\\u0009n\\u000a\\u0001\\u001f\x7f\"");
}

TEST(JsonString, KeepsWellFormedUtf8ByteForByte) {
  // U+00E9, U+0800, U+D7FF, U+E000, U+FFFD, U+10000, U+10FFFF: each range's edges.
  for (const std::string text : {"\xc3\xa9", "\xe0\xa0\x80", "\xed\x9f\xbf", "\xee\x80\x80",
                                 "\xef\xbf\xbd", "\xf0\x90\x80\x80", "\xf4\x8f\xbf\xbf"})
    EXPECT_EQ(json_string("x" + text + "y"), "\"x" + text + "y\"") << text;
}

// One U+FFFD for each maximal subpart (Unicode 15, Sec. 3.9, and its Table 3-8's example).
TEST(JsonString, ReplacesEachMaximalSubpartOfIllFormedUtf8ByOneReplacementCharacter) {
  const std::string r = "\\ufffd";
  // A lone continuation byte, bytes that never occur, a Latin-1 e-acute.
  EXPECT_EQ(json_string("a\x80z"), "\"a" + r + "z\"");
  EXPECT_EQ(json_string("\xff\xfe"), "\"" + r + r + "\"");
  EXPECT_EQ(json_string("caf\xe9.yaml"), "\"caf" + r + ".yaml\"");
  // Overlong forms of '/', U+07FF and U+FFFF, a surrogate (U+D800), above U+10FFFF: their second
  // byte is out of the lead's range, so every byte is a subpart of its own.
  EXPECT_EQ(json_string("\xc0\xaf"), "\"" + r + r + "\"");
  EXPECT_EQ(json_string("\xe0\x9f\xbf"), "\"" + r + r + r + "\"");
  EXPECT_EQ(json_string("\xf0\x8f\xbf\xbf"), "\"" + r + r + r + r + "\"");
  EXPECT_EQ(json_string("\xed\xa0\x80"), "\"" + r + r + r + "\"");
  EXPECT_EQ(json_string("\xf4\x90\x80\x80"), "\"" + r + r + r + r + "\"");
  // A sequence cut short by the end or by another byte: one replacement for what there is.
  EXPECT_EQ(json_string("\xe2\x82"), "\"" + r + "\"");
  EXPECT_EQ(json_string("\xe2\x82z\xc3\xa9"), "\"" + r + "z\xc3\xa9\"");
  EXPECT_EQ(json_string("\xf0\x9f\x98"), "\"" + r + "\"");
  // Table 3-8: 61 F1 80 80 E1 80 C2 62 80 63 80 BF 64 reads a, FFFD, FFFD, FFFD, b, FFFD, c,
  // FFFD, FFFD, d.
  EXPECT_EQ(json_string("\x61\xf1\x80\x80\xe1\x80\xc2\x62\x80\x63\x80\xbf\x64"),
            "\"a" + r + r + r + "b" + r + "c" + r + r + "d\"");
}

TEST(JsonNumber, ShortestRoundTripTextAndNullWhereNotFinite) {
  EXPECT_EQ(json_number(0.0), "0");
  EXPECT_EQ(json_number(9.4e-11), "9.4e-11");
  EXPECT_EQ(json_number(1.5), "1.5");
  EXPECT_EQ(std::stod(json_number(0.1 + 0.2)), 0.1 + 0.2);
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(std::nan("")), "null");
}

}  // namespace
}  // namespace tide
