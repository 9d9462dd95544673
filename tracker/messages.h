// Pieces of error messages shared by the readers of text files (traces here, the operator's
// scripts), so that all of them quote and print numbers alike.
#pragma once

#include <string>
#include <string_view>

#include "number_text.h"

namespace lifeline::tracker {

inline std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

using common::number_text;  // shortest round-trip form of a number

}  // namespace lifeline::tracker
