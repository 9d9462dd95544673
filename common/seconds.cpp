#include "seconds.h"

#include <charconv>
#include <cstring>
#include <limits>

namespace lifeline::common {

namespace {

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// Reads [+-]digits[.digits][(e|E)[+-]digits] from the start of s into the digits written and
// the power of ten they stand for; false unless that is the whole of s.
bool read_decimal(std::string_view s, bool& negative, std::string& digits, long long& exponent) {
  std::size_t i = 0;
  negative = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  exponent = 0;  // value = digits * 10^exponent
  while (i < s.size() && is_digit(s[i])) digits += s[i++];
  if (i < s.size() && s[i] == '.') {
    for (++i; i < s.size() && is_digit(s[i]); ++i) {
      digits += s[i];
      --exponent;
    }
  }
  if (digits.empty()) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool exponent_negative = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) exponent_negative = s[i++] == '-';
    const std::size_t first = i;
    long long e = 0;
    while (i < s.size() && is_digit(s[i])) {
      if (e < 1'000'000'000) e = e * 10 + (s[i] - '0');  // saturate: far beyond any range
      ++i;
    }
    if (i == first) return false;
    exponent += exponent_negative ? -e : e;
  }
  return i == s.size();
}

}  // namespace

SecondsResult parse_seconds_ns(std::string_view text, std::int64_t& ns) {
  bool negative = false;
  std::string digits;  // every digit written, integer part then fraction
  long long exponent = 0;
  if (!read_decimal(text, negative, digits, exponent)) return SecondsResult::not_a_number;

  const std::size_t lead = digits.find_first_not_of('0');
  if (lead == std::string::npos) {  // zero, whatever the exponent
    ns = 0;
    return SecondsResult::ok;
  }
  digits.erase(0, lead);
  const std::size_t last = digits.find_last_not_of('0');
  exponent += static_cast<long long>(digits.size() - 1 - last);
  digits.resize(last + 1);

  const long long ns_exponent = exponent + 9;               // value = digits * 10^ns_exponent ns
  if (ns_exponent < 0) return SecondsResult::not_whole_ns;  // the last digit is not zero
  if (static_cast<long long>(digits.size()) + ns_exponent > 19) return SecondsResult::out_of_range;
  std::uint64_t magnitude = 0;  // at most 19 digits: below 10^19 < 2^64
  for (char c : digits) magnitude = magnitude * 10 + static_cast<std::uint64_t>(c - '0');
  for (long long k = 0; k < ns_exponent; ++k) {
    if (magnitude > std::numeric_limits<std::uint64_t>::max() / 10)
      return SecondsResult::out_of_range;
    magnitude *= 10;
  }
  const std::uint64_t limit = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  if (magnitude > limit + (negative ? 1 : 0)) return SecondsResult::out_of_range;
  if (!negative)
    ns = static_cast<std::int64_t>(magnitude);
  else if (magnitude == limit + 1)
    ns = std::numeric_limits<std::int64_t>::min();
  else
    ns = -static_cast<std::int64_t>(magnitude);
  return SecondsResult::ok;
}

char* write_seconds(char* out, char* end, std::int64_t ns) {
  std::uint64_t mag = ns < 0 ? 0 - static_cast<std::uint64_t>(ns) : static_cast<std::uint64_t>(ns);
  if (ns < 0) {
    if (out == end) return nullptr;
    *out++ = '-';
  }
  auto r = std::to_chars(out, end, mag / 1000000000u);
  if (r.ec != std::errc()) return nullptr;
  out = r.ptr;
  std::uint64_t frac = mag % 1000000000u;
  if (frac == 0) return out;
  char digits[9];
  for (int i = 8; i >= 0; --i, frac /= 10) digits[i] = static_cast<char>('0' + frac % 10);
  int n = 9;
  while (digits[n - 1] == '0') --n;
  if (end - out < n + 1) return nullptr;
  *out++ = '.';
  std::memcpy(out, digits, static_cast<std::size_t>(n));
  return out + n;
}

std::string format_time_ns(std::int64_t ns) {
  char buf[32];
  char* end = write_seconds(buf, buf + sizeof buf, ns);
  return std::string(buf, end);
}

}  // namespace lifeline::common
