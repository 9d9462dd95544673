// Time as exact integer nanoseconds, to and from decimal seconds: a scenario's "0.001" is
// 1000000 ns with no rounding, and a time is written back as the decimal it is ("1.25").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace lifeline::common {

enum class SecondsResult { ok, not_a_number, not_whole_ns, out_of_range };

// Exact decimal seconds ("0.01", "-0.5", "1e-3", "120", "+2.") to integer nanoseconds; ns is
// written only when the result is ok. Not whole: a digit below the nanosecond is not zero.
// Out of range: beyond the int64 nanoseconds (about 292 years either way).
SecondsResult parse_seconds_ns(std::string_view text, std::int64_t& ns);

// Writes the exact decimal seconds of ns into [out, end): 1250000000 -> "1.25", -1 ->
// "-0.000000001"; returns the new end, or nullptr if it does not fit (22 characters always do).
// Allocates nothing.
char* write_seconds(char* out, char* end, std::int64_t ns);

// The same as a string.
std::string format_time_ns(std::int64_t ns);

// ns as a double number of seconds, the one conversion everyone uses (the master and its node
// processes compute the same doubles).
inline double seconds(std::int64_t ns) {
  return static_cast<double>(ns) / 1e9;
}

}  // namespace lifeline::common
