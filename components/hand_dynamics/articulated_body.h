// Forward dynamics by Featherstone's articulated-body algorithm: qdd = f(q, qd, Q_e, 0) of (2),
// in O(n). The articulated inertias it leaves in HandData are the factorisation of M(q) that
// delassus.h reuses for M^-1 J^T.
#pragma once

#include "hand_data.h"

namespace lifeline::hand_dynamics {

// Runs forward_kinematics on data.q, then the three ABA passes with generalized forces tau
// (N for the prismatic joints, N m for the revolute ones; (7) gives them) and a uniform
// gravity field (m/s^2, CCS; zero in orbit), entering as the base acceleration -gravity.
// Writes data.qdd and the ABA workspace. Allocates nothing. Nothing divides by cos(phi): at
// phi = +-90 deg (gimbal lock of the z-x-y chain) d_theta is the wrist armature alone, which
// keeps the result finite.
void forward_dynamics(const HandModel& model, HandData& data, const JointVector& tau,
                      const Vec3& gravity = Vec3::Zero());

}  // namespace lifeline::hand_dynamics
