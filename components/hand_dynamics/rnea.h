// Inverse dynamics by the recursive Newton-Euler algorithm: tau = M(q) qdd + C(q, qd) qd + g(q),
// the left-hand side of (1) without constraints. An independent check of forward_dynamics
// (with qdd = 0 it gives the bias C qd + g) and nothing else; not on the per-step path.
#pragma once

#include "hand_data.h"

namespace lifeline::hand_dynamics {

JointVector inverse_dynamics(const HandModel& model, const JointVector& q, const JointVector& qd,
                             const JointVector& qdd, const Vec3& gravity = Vec3::Zero());

}  // namespace lifeline::hand_dynamics
