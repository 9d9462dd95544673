// Forward kinematics of a hand: the pose of every body from q, and the Jacobian rows of points
// on bodies. Pure geometry: hand_dynamics builds its contact rows (1), (4) on it, the devices'
// inverse kinematics aims the fingers with it, and the renderer poses the gloves by it.
#pragma once

#include "world/hand_model.h"

namespace lifeline::world {

// A hand's coordinates and rates, and the poses forward_kinematics derives from q. Fixed-size:
// nothing here allocates.
struct HandKinematics {
  JointVector q = JointVector::Zero();                // m, rad (q[1..21], docs/interfaces.md)
  JointVector qd = JointVector::Zero();               // m/s, rad/s
  std::array<SpatialTransform, kDof> parent_to_body;  // Xup_i = XJ_i Xtree_i
  std::array<SpatialTransform, kDof> ccs_to_body;     // X0_i = Xup_i X0_parent
};

// Fills parent_to_body (Xup) and ccs_to_body (X0) from q. Allocates nothing.
void forward_kinematics(const HandModel& model, HandKinematics& data);

// Pose of body i in CCS (after forward_kinematics): its rotation (body -> CCS coordinates) and
// the position of its frame's origin.
inline Mat3 body_rotation(const HandKinematics& data, int i) {
  return data.ccs_to_body[i].rotation.transpose();
}
inline Vec3 body_origin(const HandKinematics& data, int i) {
  return data.ccs_to_body[i].origin;
}
// A point fixed in body i, given in the body's frame, in CCS.
inline Vec3 body_point(const HandKinematics& data, int i, const Vec3& point_in_body) {
  return body_origin(data, i) + body_rotation(data, i) * point_in_body;
}

// Row J such that J qd = direction . (velocity of the material point of `body` now at
// `point`), both in CCS. Non-zero only on the body's ancestors (and itself): a revolute joint
// contributes direction . (axis x (point - joint origin)), a prismatic one direction . axis.
// Needs forward_kinematics.
JointVector point_jacobian_row(const HandModel& model, const HandKinematics& data, int body,
                               const Vec3& point, const Vec3& direction);

// Velocity in CCS of the material point of `body` now at `point` (CCS), from qd.
Vec3 point_velocity(const HandModel& model, const HandKinematics& data, int body,
                    const Vec3& point);

}  // namespace lifeline::world
