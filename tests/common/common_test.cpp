// The common layer: the shortest round-trip text of a double (no longer than printf's
// shortest %.*g that reads back), exact decimal seconds both ways, XML escaping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "number_text.h"
#include "seconds.h"
#include "xml_text.h"

namespace lifeline::common {
namespace {

// printf's shortest %.*g that reads back as v: the shortest text must be no longer.
std::string shortest_printf(double v) {
  char buf[64];
  for (int p = 1; p < 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(NumberText, ShortestTextThatReadsBack) {
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(-1), "-1");
  EXPECT_EQ(number_text(270), "270");
  EXPECT_EQ(number_text(0.0087266), "0.0087266");
  EXPECT_EQ(number_text(1e-9), "1e-09");
  EXPECT_EQ(number_text(-0.0), "-0");
  EXPECT_EQ(number_text(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(number_text(-std::numeric_limits<double>::min()), "-2.2250738585072014e-308");

  std::mt19937_64 bits(13);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t b = bits();
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string text = number_text(v);
    const double back = std::strtod(text.c_str(), nullptr);
    std::uint64_t back_bits;
    std::memcpy(&back_bits, &back, sizeof back);
    ASSERT_EQ(back_bits, b) << text;
    ASSERT_LE(text.size(), shortest_printf(v).size()) << text;
  }
}

TEST(FormatTimeNs, ExactDecimalSeconds) {
  EXPECT_EQ(format_time_ns(0), "0");
  EXPECT_EQ(format_time_ns(10'000'000), "0.01");
  EXPECT_EQ(format_time_ns(1'250'000'000), "1.25");
  EXPECT_EQ(format_time_ns(-500'000'000), "-0.5");
  EXPECT_EQ(format_time_ns(1), "0.000000001");
  EXPECT_EQ(format_time_ns(-1), "-0.000000001");
  EXPECT_EQ(format_time_ns(3'000'000'000), "3");
  EXPECT_EQ(format_time_ns(100'000'000'000), "100");
  EXPECT_EQ(format_time_ns(123'456'789'012), "123.456789012");
  EXPECT_EQ(format_time_ns(std::numeric_limits<std::int64_t>::max()), "9223372036.854775807");
  EXPECT_EQ(format_time_ns(std::numeric_limits<std::int64_t>::min()), "-9223372036.854775808");
  // A run of 0.1 s steps never drifts: step n is exactly n/10 s.
  for (std::int64_t n = 0; n <= 100000; n += 7) {
    std::string s = format_time_ns(n * 100'000'000);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), static_cast<double>(n) / 10) << s;
  }
}

TEST(ParseSecondsNs, ExactDecimals) {
  const auto ns = [](const std::string& text) {
    std::int64_t value = -12345;
    EXPECT_EQ(parse_seconds_ns(text, value), SecondsResult::ok) << text;
    return value;
  };
  EXPECT_EQ(ns("0.01"), 10'000'000);
  EXPECT_EQ(ns("1e-3"), 1'000'000);
  EXPECT_EQ(ns("120"), 120'000'000'000);
  EXPECT_EQ(ns("0"), 0);
  EXPECT_EQ(ns("-0"), 0);
  EXPECT_EQ(ns("0e99999999999999999999"), 0);
  EXPECT_EQ(ns("1e-9"), 1);
  EXPECT_EQ(ns("100e-11"), 1);
  EXPECT_EQ(ns("+1.5E+2"), 150'000'000'000);
  EXPECT_EQ(ns(".5"), 500'000'000);
  EXPECT_EQ(ns("5."), 5'000'000'000);
  EXPECT_EQ(ns("-2.25"), -2'250'000'000);
  EXPECT_EQ(ns("0.000000001000"), 1);
  EXPECT_EQ(ns("000180.000"), 180'000'000'000);
  EXPECT_EQ(ns("9223372036.854775807"), 9'223'372'036'854'775'807);
  EXPECT_EQ(ns("-9223372036.854775808"), -9'223'372'036'854'775'807 - 1);
}

TEST(ParseSecondsNs, RejectsWhatIsNotAWholeNanosecondNumber) {
  for (const char* text : {"1.0000000001",
                           "abc",
                           "1e30",
                           "9223372036.854775808",
                           "-9223372036.854775809",
                           "1e99999999999999999999",
                           "1e-10",
                           "",
                           ".",
                           "-",
                           "+",
                           "1e",
                           "1e+",
                           "e5",
                           "1.2.3",
                           " 1",
                           "1 ",
                           "0x10",
                           "1_000",
                           "inf",
                           "nan",
                           "1s",
                           "--1",
                           "1,5",
                           "0.00000000000000000000000000000000000000001"}) {
    std::int64_t value = -12345;
    EXPECT_NE(parse_seconds_ns(text, value), SecondsResult::ok) << text;
    EXPECT_EQ(value, -12345) << text;  // left alone
  }
}

TEST(WriteSeconds, InAGivenBufferOrNotAtAll) {
  char buf[22];
  const std::int64_t longest = std::numeric_limits<std::int64_t>::min();
  char* end = write_seconds(buf, buf + sizeof buf, longest);
  ASSERT_NE(end, nullptr);
  EXPECT_EQ(std::string(buf, end), "-9223372036.854775808");
  EXPECT_EQ(write_seconds(buf, buf + 20, longest), nullptr);  // one short
  EXPECT_EQ(write_seconds(buf, buf, 0), nullptr);
  EXPECT_EQ(write_seconds(buf, buf, -1), nullptr);
  end = write_seconds(buf, buf + 2, 1'500'000'000);  // "1" fits, ".5" does not
  EXPECT_EQ(end, nullptr);
}

TEST(ParseSecondsNs, SaysWhyATextIsRejected) {
  std::int64_t ns = 0;
  EXPECT_EQ(parse_seconds_ns("fast", ns), SecondsResult::not_a_number);
  EXPECT_EQ(parse_seconds_ns("1e-10", ns), SecondsResult::not_whole_ns);
  EXPECT_EQ(parse_seconds_ns("0.0000000001", ns), SecondsResult::not_whole_ns);
  EXPECT_EQ(parse_seconds_ns("1e30", ns), SecondsResult::out_of_range);
  EXPECT_EQ(parse_seconds_ns("-9223372036.854775809", ns), SecondsResult::out_of_range);
}

TEST(ParseSecondsNs, ReadsBackEveryTimeItsTextWrites) {
  std::mt19937_64 gen(7);
  for (int i = 0; i < 20000; ++i) {
    const auto t = static_cast<std::int64_t>(gen());
    std::int64_t back = 0;
    ASSERT_EQ(parse_seconds_ns(format_time_ns(t), back), SecondsResult::ok) << t;
    ASSERT_EQ(back, t);
  }
}

TEST(Seconds, NanosecondsAsADouble) {
  EXPECT_EQ(seconds(1'250'000'000), 1.25);
  EXPECT_EQ(seconds(10'000'000), 0.01);  // the double nearest 0.01, as 0.01 reads
  EXPECT_EQ(seconds(-1), -1e-9);
}

TEST(XmlEscape, AmpersandAnglesAndDoubleQuotes) {
  EXPECT_EQ(xml_escape("plain text 1.5 m/s"), "plain text 1.5 m/s");
  EXPECT_EQ(xml_escape("a<b && c>\"d\""), "a&lt;b &amp;&amp; c&gt;&quot;d&quot;");
  EXPECT_EQ(xml_escape("it's"), "it's");  // attributes are written in double quotes
  EXPECT_EQ(xml_escape(""), "");
}

}  // namespace
}  // namespace lifeline::common
