#include "world/panel.h"

#include <algorithm>

namespace lifeline::world {
namespace {

// Sources and estimates. SAFER's hand controller module (NASA JSC, SAFER flight test, STS-64)
// sits in front of the lower chest with a forward-pointing grip for the right hand and the
// switches for the left; its drawings are not public, so sizes are estimates that fit a gloved
// finger (an EVA glove's fingertip is about 25 mm across):
// - housing 100 x 240 x 60 mm, its top face 190 mm below the chest origin, 250-350 mm forward;
// - toggles: 25 mm levers of 4 mm radius, 35 mm apart, +-20 deg throw, 3 g; the detent holds
//   each against a stop with 0.004 N m and needs about 0.9 N at the tip to flip;
// - RTRN: a 14 x 14 mm cap, 4 mm travel, 1.5 N preload rising to 2.7 N;
// - joystick: a 75 mm grip of 16 mm radius, 60 g; +-6 mm of X travel against 3 N,
//   +-0.3 rad of each turn against about 1.6 N at the tip; the AAH cap on top near the tip,
//   12 x 12 mm, 3 mm travel, 1 N preload.
constexpr double kLever = 0.025;
constexpr double kGripLength = 0.075;
constexpr double kGripRadius = 0.016;

const PanelParameters kSaferHandController{
    .housing = {Vec3(0.30, 0.0, 0.22), Mat3::Identity(), Vec3(0.05, 0.12, 0.03)},
    .pwr_pivot = Vec3(0.29, -0.080, 0.19),
    .mode_pivot = Vec3(0.29, -0.045, 0.19),
    .lever_length = kLever,
    .lever_radius = 0.004,
    .rtrn_rest = Vec3(0.29, 0.0, 0.19 - 0.004 - 0.003),
    .rtrn_half = Vec3(0.007, 0.007, 0.003),
    .joy_pivot = Vec3(0.26, 0.07, 0.15),
    .grip_length = kGripLength,
    .grip_radius = kGripRadius,
    .aah_rest = Vec3(0.055, 0.0, -(kGripRadius + 0.003 + 0.003)),
    .aah_half = Vec3(0.006, 0.006, 0.003),
    .elements = {{
        {Reading::pwr_switch, 0.003 * kLever* kLever / 3, 0.05, 0.0, 2e-4, -0.35, 0.35, true},
        {Reading::mode_switch, 0.003 * kLever* kLever / 3, 0.05, 0.0, 2e-4, -0.35, 0.35, true},
        {Reading::rtrn_button, 0.005, 300.0, 1.5, 0.5, 0.0, 0.004, false},
        {Reading::joy_x, 0.06, 500.0, 0.0, 5.0, -0.006, 0.006, false},
        {Reading::joy_y, 0.06 * kGripLength* kGripLength / 3, 0.4, 0.0, 0.01, -0.3, 0.3, false},
        {Reading::joy_z, 0.06 * kGripLength* kGripLength / 3, 0.4, 0.0, 0.01, -0.3, 0.3, false},
        {Reading::joy_rot, 0.06 * kGripRadius* kGripRadius / 2, 0.1, 0.0, 1.2e-3, -0.3, 0.3, false},
        {Reading::aah_button, 0.002, 200.0, 1.0, 0.3, 0.0, 0.003, false},
    }},
};

const Vec3 kLeverHinge(0.0, -1.0, 0.0);  // + angle swings the tip toward +x

Vec3 lever_tip(const Vec3& pivot, double length, double angle) {
  return pivot + rotation_about(kLeverHinge, angle) * Vec3(0.0, 0.0, -length);
}

}  // namespace

const PanelParameters& safer_hand_controller() {
  return kSaferHandController;
}

PanelPose panel_pose(const PanelParameters& p, const PanelVector& q) {
  PanelPose pose;
  pose.is_box[kHousing] = true;
  pose.box[kHousing] = p.housing;
  pose.capsule[kPwrLever] = {p.pwr_pivot, lever_tip(p.pwr_pivot, p.lever_length, q[kPwr]),
                             p.lever_radius};
  pose.capsule[kModeLever] = {p.mode_pivot, lever_tip(p.mode_pivot, p.lever_length, q[kMode]),
                              p.lever_radius};
  pose.is_box[kRtrnCap] = true;
  pose.box[kRtrnCap] = {p.rtrn_rest + Vec3(0.0, 0.0, q[kRtrn]), Mat3::Identity(), p.rtrn_half};
  // The grip's chain: X, then about z, about -y, about x, all through the moved pivot.
  pose.grip_rotation = rotation_about(Vec3::UnitZ(), q[kJoyY]) *
                       rotation_about(-Vec3::UnitY(), q[kJoyZ]) *
                       rotation_about(Vec3::UnitX(), q[kJoyRot]);
  pose.grip_origin = p.joy_pivot + Vec3(q[kJoyX], 0.0, 0.0);
  const Mat3& r = pose.grip_rotation;
  pose.turn_axes[0] = Vec3::UnitZ();
  pose.turn_axes[1] = rotation_about(Vec3::UnitZ(), q[kJoyY]) * -Vec3::UnitY();
  pose.turn_axes[2] = r.col(0);
  pose.capsule[kGrip] = {pose.grip_origin + r * Vec3(0.01, 0.0, 0.0),
                         pose.grip_origin + r * Vec3(p.grip_length, 0.0, 0.0), p.grip_radius};
  pose.is_box[kAahCap] = true;
  pose.box[kAahCap] = {pose.grip_origin + r * (p.aah_rest + Vec3(0.0, 0.0, q[kAah])), r,
                       p.aah_half};
  return pose;
}

Eigen::Matrix<double, 3, kPanelCoordinates> panel_point_jacobian(const PanelParameters& p,
                                                                 const PanelPose& pose,
                                                                 PanelShape s, const Vec3& point) {
  Eigen::Matrix<double, 3, kPanelCoordinates> j =
      Eigen::Matrix<double, 3, kPanelCoordinates>::Zero();
  switch (s) {
    case kPwrLever:
      j.col(kPwr) = kLeverHinge.cross(point - p.pwr_pivot);
      break;
    case kModeLever:
      j.col(kMode) = kLeverHinge.cross(point - p.mode_pivot);
      break;
    case kRtrnCap:
      j.col(kRtrn) = Vec3::UnitZ();
      break;
    case kAahCap:
      j.col(kAah) = pose.grip_rotation.col(2);
      [[fallthrough]];
    case kGrip: {
      const Vec3 arm = point - pose.grip_origin;
      j.col(kJoyX) = Vec3::UnitX();
      j.col(kJoyY) = pose.turn_axes[0].cross(arm);
      j.col(kJoyZ) = pose.turn_axes[1].cross(arm);
      j.col(kJoyRot) = pose.turn_axes[2].cross(arm);
      break;
    }
    case kHousing:
    case kPanelShapes:
      break;
  }
  return j;
}

PanelReadings panel_readings(const PanelParameters& p, const PanelVector& q) {
  auto unit = [&](int i) {  // [lower, upper] -> [0, 1]
    const ElementParameters& e = p.elements[i];
    return std::clamp((q[i] - e.lower) / (e.upper - e.lower), 0.0, 1.0);
  };
  auto centred = [&](int i) {  // [lower, upper] -> [-1, 1], 0 at rest
    return std::clamp(q[i] / p.elements[i].upper, -1.0, 1.0);
  };
  PanelReadings r;
  r.pwr_switch = unit(kPwr);
  r.mode_switch = unit(kMode);
  r.rtrn_button = unit(kRtrn);
  r.aah_button = unit(kAah);
  r.joy_x = centred(kJoyX);
  r.joy_y = centred(kJoyY);
  r.joy_z = centred(kJoyZ);
  r.joy_rot = centred(kJoyRot);
  return r;
}

PanelVector panel_coordinates(const PanelParameters& p, const PanelReadings& r) {
  auto unit = [&](int i, double reading) {
    const ElementParameters& e = p.elements[i];
    return e.lower + std::clamp(reading, 0.0, 1.0) * (e.upper - e.lower);
  };
  auto centred = [&](int i, double reading) {
    return std::clamp(reading, -1.0, 1.0) * p.elements[i].upper;
  };
  PanelVector q;
  q[kPwr] = unit(kPwr, r.pwr_switch);
  q[kMode] = unit(kMode, r.mode_switch);
  q[kRtrn] = unit(kRtrn, r.rtrn_button);
  q[kAah] = unit(kAah, r.aah_button);
  q[kJoyX] = centred(kJoyX, r.joy_x);
  q[kJoyY] = centred(kJoyY, r.joy_y);
  q[kJoyZ] = centred(kJoyZ, r.joy_z);
  q[kJoyRot] = centred(kJoyRot, r.joy_rot);
  return q;
}

PanelVector panel_rest(const PanelParameters& p) {
  PanelVector q = PanelVector::Zero();
  q[kPwr] = p.elements[kPwr].lower;
  q[kMode] = p.elements[kMode].lower;
  return q;
}

}  // namespace lifeline::world
