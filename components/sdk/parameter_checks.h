// The checks a model's validate() makes of its parameters, each throwing std::invalid_argument
// in the one wording all components use: "mass must be positive and finite, got -1". Plain
// C++, no FMI: models include it as well as bindings (a binding reports the text as its
// ModelError).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "number_text.h"
#include "vector_names.h"

namespace lifeline::sdk {

// "<name> must be <requirement>, got <value>".
[[noreturn]] inline void reject_parameter(std::string_view name, std::string_view requirement,
                                          double value) {
  throw std::invalid_argument(std::string(name) + " must be " + std::string(requirement) +
                              ", got " + common::number_text(value));
}

inline void require_finite(std::string_view name, double x) {
  if (!std::isfinite(x)) reject_parameter(name, "finite", x);
}

// > 0 (NaN is not); infinity passes: check finite first where it matters.
inline void require_positive(std::string_view name, double x) {
  if (!(x > 0.0)) reject_parameter(name, "positive", x);
}

inline void require_positive_finite(std::string_view name, double x) {
  if (!(std::isfinite(x) && x > 0.0)) reject_parameter(name, "positive and finite", x);
}

inline void require_non_negative_finite(std::string_view name, double x) {
  if (!(std::isfinite(x) && x >= 0.0)) reject_parameter(name, "non-negative and finite", x);
}

// prefix.x, prefix.y, prefix.z finite, in that order.
template <class Vector3>
void require_finite_xyz(const std::string& prefix, const Vector3& v) {
  for (int i = 0; i < 3; ++i) require_finite(prefix + "." + kXyz[i], v[i]);
}

// lower < x < upper, for finite bounds: "must be in (0, 1)".
inline void require_in_open_interval(std::string_view name, double x, double lower, double upper) {
  if (!(x > lower && x < upper)) {
    reject_parameter(
        name, "in (" + common::number_text(lower) + ", " + common::number_text(upper) + ")", x);
  }
}

}  // namespace lifeline::sdk
