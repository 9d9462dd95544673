// How a macro-step h is cut into fixed internal sub-steps, for every component with an
// integrator of its own. One helper, two rules: equal sub-steps of at most max_step
// (body_dynamics, camera_rig: any macro-step works, and a step that is a whole multiple of
// max_step is not split into one more by rounding), or sub-steps of exactly dt, which must
// divide the macro-step (hand_dynamics: its contact model is tuned for one dt). Plain C++, no
// FMI: models include it as well as bindings.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lifeline::sdk {

struct Substeps {
  std::int64_t count = 0;  // 0: nothing to integrate, or dt does not divide h (whole_substeps)
  double size = 0.0;       // s, each
};

// ceil(h / max_step) sub-steps of h / count, where a ratio within a relative 1e-9 above an
// integer (rounding, as in 0.3 / 0.1) does not add a step. None for a step that is not a
// positive finite number.
inline Substeps equal_substeps(double h, double max_step) {
  constexpr double kTolerance = 1e-9;
  constexpr double kMaxSubsteps = 4.0e18;  // fits std::int64_t
  if (!(std::isfinite(h) && h > 0.0)) return {};
  const double n = std::ceil(h / max_step * (1.0 - kTolerance));
  // Also a NaN ratio from unvalidated parameters: one step.
  const std::int64_t count = n > 1.0 ? static_cast<std::int64_t>(std::min(n, kMaxSubsteps)) : 1;
  return {count, h / static_cast<double>(count)};
}

// h / dt sub-steps of exactly dt, when that is a whole number within a relative 1e-9; none
// otherwise.
inline Substeps whole_substeps(double h, double dt) {
  if (!(std::isfinite(h) && h > 0.0)) return {};
  const long n = std::lround(h / dt);
  if (n < 1 || std::abs(static_cast<double>(n) * dt - h) > 1e-9 * h) return {};
  return {n, dt};
}

// step(k, size) for each sub-step k = 0 .. count - 1, in order.
template <class Step>
void for_each_substep(const Substeps& s, Step&& step) {
  for (std::int64_t k = 0; k < s.count; ++k) step(k, s.size);
}

// The count of equal_substeps alone.
inline std::int64_t substep_count(double h, double max_step) {
  return equal_substeps(h, max_step).count;
}

}  // namespace lifeline::sdk
