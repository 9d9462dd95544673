// From the raw device quantities (DeviceReadings) to the paper's coordinates (OperatorPose),
// and back: the controller-on-glove offset of figure 2 (M1), flex to bends (M2), and the z-x-y
// angle extraction with its branches and gimbal lock (docs/operator.md, "From raw devices").
// Nothing here allocates: both directions run every macro-step.
#pragma once

#include <array>

#include "device_readings.h"

namespace lifeline::tracker {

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

}  // namespace lifeline::tracker
