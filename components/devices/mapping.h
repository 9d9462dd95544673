// From the raw device quantities (DeviceReadings) to the paper's coordinates (OperatorPose),
// and back.
//
// Hand pose. Manus gloves give finger bends but no position, so the Touch controller strapped
// on the back of the hand over the glove (seed paper, section 2, figure 2) carries the hand's
// pose. The controller frame C sits at a fixed pose in the hand frame H (world/hand.h:
// origin at the wrist centre, palm toward +z, fingers along +x at zero angles):
//
//   p_H = R_offset p_C + t_offset      (R_offset: controller -> hand, t_offset: C's origin in H)
//
// so with the controller's tracked pose (R_ctrl: controller -> CCS, p_ctrl its origin in CCS)
//
//   R_hand = R_ctrl R_offset^T,   r_h = p_ctrl - R_hand t_offset,                         (M1)
//
// and the wrist angles q[4..6] = (theta, phi, psi) solve R_hand = Rz(theta) Rx(phi) Ry(psi)
// (ICD.md, the paper's order). Finger bends from the glove's flex f in [0, 1]:
//
//   alpha = lower + f (upper - lower),                                                    (M2)
//
// lower and upper the joint's limits in world's hand table (eva_glove_hand()). The head's
// angles solve R_head = Rz(yaw) Ry(pitch) Rx(roll) for the headset's orientation (ICD.md).
//
// Angle conventions. Without a previous pose the principal branch is returned: theta, psi,
// yaw, roll in (-pi, pi], phi, pitch in [-pi/2, pi/2]. At the gimbal lock (cos phi = 0, or cos
// pitch = 0, within 1e-12) the two outer angles turn about the same axis and only their sum or
// difference is defined: all of it goes into the first angle (theta, yaw) and the last one
// (psi, roll) is 0, or, with a previous pose, keeps its previous value. With a previous pose
// every angle triple is the one nearest the previous (least sum of squared differences) among
// both branches, (a, b, c) and (a + pi, pi - b, c + pi), and all 2 pi shifts: angles are
// unwrapped (no 2 pi jumps between consecutive samples) and a hand turning through phi = +-90
// deg goes on to phi > 90 deg instead of flipping theta and psi by pi. Whichever branch, the
// angles reproduce the input rotation to 1e-12.
//
// Nothing here allocates: both directions run every macro-step.
#pragma once

#include <array>

#include "device_readings.h"

namespace lifeline::devices {

// The controller frame's pose in the hand frame (p_H = R p_C + t, (M1)).
struct ControllerMount {
  std::array<double, 3> translation{};         // m, t_offset: C's origin in hand coordinates
  std::array<double, 4> rotation{1, 0, 0, 0};  // unit quaternion w, x, y, z: R_offset, C -> H
};

// The left hand is the mirror image of the right in the x-z plane (world/hand.h), and so
// is its strapped controller: points t -> M t, rotations R -> M R M, M = diag(1, -1, 1).
ControllerMount mirrored(const ControllerMount& mount);

struct MappingParameters {
  std::array<ControllerMount, 2> mount{};  // left, right
  // rad, per glove joint in ICD order (q[7..21]): the angle at flex 0 and at flex 1 (M2).
  std::array<double, kGloveJoints> flex_lower{};
  std::array<double, kGloveJoints> flex_upper{};
};

// Figure 2's strapping: the controller 4 cm toward the fingers from the wrist centre and 5 cm
// off the back of the hand (-z in the hand frame), its frame tilted 20 deg about the hand's y
// (nose up, away from the back of the hand) on the right hand, mirrored on the left; flex
// spans each joint's limits in eva_glove_hand().
const MappingParameters& figure2_mapping();

// The coordinates of the devices' readings: (M1), (M2) and the head's angles. Orientations
// are normalised first (a zero quaternion counts as the identity); flex is clipped to [0, 1]
// (a NaN counts as 0, straight). `previous`, if not null, is the pose of the previous sample
// of the same stream: the angles then stay continuous with it (see the conventions above).
OperatorPose to_operator_pose(const DeviceReadings& d, const MappingParameters& m,
                              const OperatorPose* previous);
inline OperatorPose to_operator_pose(const DeviceReadings& d, const MappingParameters& m) {
  return to_operator_pose(d, m, nullptr);
}

// The inverse: what the devices read in pose p (quaternions with w >= 0). Bends outside a
// joint's [lower, upper] give flex clipped to [0, 1], the glove's range.
DeviceReadings to_device_readings(const OperatorPose& p, const MappingParameters& m);

}  // namespace lifeline::devices
