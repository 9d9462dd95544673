// Pieces of the devices' error messages, shared by the script and trace parsers so that both
// quote and print numbers alike.
#pragma once

#include <string>
#include <string_view>

#include "number_text.h"

namespace lifeline::devices {

inline std::string quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

using common::number_text;  // shortest round-trip form of a number

}  // namespace lifeline::devices
