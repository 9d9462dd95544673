// The jetpack's hand controller (the paper's figure 6, the SAFER hand controller module) as
// bodies the fingers push: two toggles with a detent (PWR, MODE), the spring-return RTRN
// button, and the four-axis joystick (X displacement and rotations about Z, Y and X, spring-
// centred) with its attitude-hold button. Each element moves on one coordinate of its own
// (the joystick on four, in a chain); the housing is fixed in CCS.
//
// The grip points forward (+x), as on SAFER's hand controller, so that the paper's axes read
// naturally: pushing it moves X; turning it about Z moves the tip along Y (joy.y); about Y,
// the tip along Z (joy.z); twisting it about X is Rot (joy.rot).
#pragma once

#include <array>

#include "collision.h"
#include "spatial.h"

namespace lifeline::hand_dynamics {

// The panel's coordinates, in this order (PanelModel::element).
enum PanelCoordinate {
  kPwr = 0,  // rad, the PWR lever's angle; + toward +x (away from the trainee) = on
  kMode,     // rad, the MODE lever; + = TRAN
  kRtrn,     // m, how far the RTRN cap is pressed in
  kJoyX,     // m, the grip pushed along +x
  kJoyY,     // rad, about +z: the tip toward +y
  kJoyZ,     // rad, about -y: the tip toward +z
  kJoyRot,   // rad, twist about the grip's x
  kAah,      // m, how far the attitude-hold cap (on the grip) is pressed in
  kPanelCoordinates
};

using PanelVector = Eigen::Matrix<double, kPanelCoordinates, 1>;

// How an element resists: a spring toward its rest position (toggles: toward whichever end
// is nearer, the detent), with a preload for the buttons, viscous damping, and hard stops.
struct ElementParameters {
  const char* name;     // the ICD.md reading it gives
  double inertia;       // kg (buttons, the grip's X) or kg m^2 (levers, the grip's turns)
  double stiffness;     // N/m or N m/rad
  double preload;       // N or N m at rest (buttons), toward rest
  double damping;       // N s/m or N m s/rad
  double lower, upper;  // the stops, m or rad
  bool detent;          // two stable ends (toggles) instead of one rest position at 0
};

struct PanelParameters {
  Box housing;                        // fixed, CCS
  Vec3 pwr_pivot, mode_pivot;         // CCS: the levers' hinges, on the housing's top face
  double lever_length, lever_radius;  // m
  Vec3 rtrn_rest;                     // CCS: the RTRN cap's centre, not pressed
  Vec3 rtrn_half;                     // m, the cap's half sizes
  Vec3 joy_pivot;                     // CCS: the grip's base, where its axes meet
  double grip_length, grip_radius;    // m, along +x
  Vec3 aah_rest;                      // grip frame: the AAH cap's centre, not pressed
  Vec3 aah_half;                      // m
  std::array<ElementParameters, kPanelCoordinates> elements;
};

// The project's panel (sizes from SAFER's hand controller where known, estimates otherwise).
const PanelParameters& safer_hand_controller();

// The shapes of the panel a hand can touch, posed by the panel's coordinates.
enum PanelShape { kHousing = 0, kPwrLever, kModeLever, kRtrnCap, kGrip, kAahCap, kPanelShapes };

struct PanelPose {
  std::array<bool, kPanelShapes> is_box{};
  std::array<Box, kPanelShapes> box{};
  std::array<Capsule, kPanelShapes> capsule{};
  Mat3 grip_rotation = Mat3::Identity();  // grip frame -> CCS
  Vec3 grip_origin = Vec3::Zero();        // CCS
  // The axes of the grip's turns in CCS (joy.y, joy.z, joy.rot), each carried by the turns
  // before it in the chain.
  std::array<Vec3, 3> turn_axes{};
};

PanelPose panel_pose(const PanelParameters& p, const PanelVector& q);

// The rate of change of a point fixed to shape s, at `point` (CCS), per unit rate of each
// panel coordinate: the columns of the obstacle's point Jacobian (zero for the housing and
// for coordinates that do not move the shape).
Eigen::Matrix<double, 3, kPanelCoordinates> panel_point_jacobian(const PanelParameters& p,
                                                                 const PanelPose& pose,
                                                                 PanelShape s, const Vec3& point);

// The element's generalized force (spring, detent, preload, damping) at q, qd.
PanelVector panel_forces(const PanelParameters& p, const PanelVector& q, const PanelVector& qd);
// d(force)/dq per coordinate: the stiffness an implicit step uses.
PanelVector panel_stiffness(const PanelParameters& p, const PanelVector& q);

// The readings of ICD.md, normalised: toggles and buttons in [0, 1], the joystick's axes in
// [-1, 1] (0 neutral).
struct PanelReadings {
  double pwr_switch = 0, mode_switch = 0, rtrn_button = 0, aah_button = 0;
  double joy_x = 0, joy_y = 0, joy_z = 0, joy_rot = 0;
};
PanelReadings panel_readings(const PanelParameters& p, const PanelVector& q);
// The inverse: the coordinates that give these readings (readings clamped to their ranges),
// for drawing the panel from readings alone.
PanelVector panel_coordinates(const PanelParameters& p, const PanelReadings& r);

// The rest position: toggles off (at their lower stops), buttons out, joystick neutral.
PanelVector panel_rest(const PanelParameters& p);

}  // namespace lifeline::hand_dynamics
