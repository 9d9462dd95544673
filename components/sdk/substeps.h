// How many fixed internal sub-steps of at most max_step cover a macro-step h: the one rule
// every component with its own integrator follows, so that any macro-step works and a step
// that is a whole multiple of max_step is not split into one more by rounding. Plain C++, no
// FMI: models include it as well as bindings.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lifeline::sdk {

// 0 for a step that is not a positive finite number (nothing to integrate).
inline std::int64_t substep_count(double h, double max_step) {
  constexpr double kTolerance = 1e-9;      // h = k max_step within rounding gives k, not k + 1
  constexpr double kMaxSubsteps = 4.0e18;  // fits std::int64_t
  if (!(std::isfinite(h) && h > 0.0)) return 0;
  const double n = std::ceil(h / max_step * (1.0 - kTolerance));
  if (!(n > 1.0)) return 1;  // also a NaN ratio from unvalidated parameters
  return static_cast<std::int64_t>(std::min(n, kMaxSubsteps));
}

}  // namespace lifeline::sdk
