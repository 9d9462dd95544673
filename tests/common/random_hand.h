// Random states of a hand (world/hand.h) for the tests, drawn the same way in every suite.
#pragma once

#include <numbers>
#include <random>

#include "world/hand_model.h"

namespace lifeline::world::testing {

// A configuration anywhere in the workspace: base anywhere, fingers within their limits.
inline JointVector random_configuration(const HandModel& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVector q;
  for (int i = 0; i < kDof; ++i) {
    const Body& b = model.body(i);
    if (i < 3) {
      q[i] = 0.6 * (2.0 * u(rng) - 1.0);
    } else if (i < kBaseDof) {
      q[i] = std::numbers::pi * (2.0 * u(rng) - 1.0);
    } else {
      q[i] = b.lower_limit + u(rng) * (b.upper_limit - b.lower_limit);
    }
  }
  return q;
}

// Rates of a brisk hand motion: 0.3 m/s, 2 rad/s.
inline JointVector random_rates(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  JointVector qd;
  for (int i = 0; i < kDof; ++i) qd[i] = (i < 3 ? 0.3 : 2.0) * u(rng);
  return qd;
}

// Uniform on the unit sphere.
inline Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

}  // namespace lifeline::world::testing
