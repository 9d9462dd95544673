// What the trainee's devices deliver, before and after mapping to the paper's coordinates.
//
// DeviceReadings are the raw quantities of the seed's hardware block (section 2): the Rift
// headset's orientation, each Touch controller's pose, and each Manus glove's finger flex.
// Poses are in the calibrated torso frame CCS (docs/interfaces.md: x forward, y right, z toward the
// feet, origin at the chest): a bridge for a particular tracker converts from its room frame once,
// at calibration, so everything past the bridge speaks CCS.
//
// OperatorPose is what the rest of the system consumes: docs/interfaces.md's q_d per hand and the
// head's angles relative to the torso.
#pragma once

#include <array>

namespace lifeline::tracker {

inline constexpr int kGloveJoints = 15;  // thumb, index, middle, ring, little; 3 each

struct ControllerPose {
  std::array<double, 3> position{};               // m, CCS
  std::array<double, 4> orientation{1, 0, 0, 0};  // unit quaternion w, x, y, z: controller -> CCS
};

struct DeviceReadings {
  std::array<double, 4> headset{1, 0, 0, 0};   // unit quaternion w, x, y, z: head -> CCS
  std::array<ControllerPose, 2> controller{};  // left, right
  // Per glove (left, right), per joint in ICD order (q[7..21]): 0 = straight, 1 = fully bent.
  std::array<std::array<double, kGloveJoints>, 2> flex{};
};

struct OperatorPose {
  std::array<std::array<double, 21>, 2>
      qd{};                      // left, right: docs/interfaces.md q_d[1..21], m and rad
  std::array<double, 3> head{};  // yaw, pitch, roll, rad (docs/interfaces.md head.*)
};

}  // namespace lifeline::tracker
