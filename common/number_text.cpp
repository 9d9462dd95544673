#include "number_text.h"

#include <charconv>

namespace lifeline::common {

std::string number_text(double v) {
  char buf[32];  // the longest shortest form, "-2.2250738585072014e-308", is 24
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace lifeline::common
