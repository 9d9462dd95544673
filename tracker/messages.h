// Pieces of error messages shared by the readers of text files (traces here, the operator's
// scripts), so that all of them quote and print numbers alike.
#pragma once

#include <array>
#include <charconv>
#include <string>
#include <string_view>

namespace lifeline::tracker {

inline std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

// Shortest round-trip form of a number.
inline std::string number_text(double v) {
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

}  // namespace lifeline::tracker
