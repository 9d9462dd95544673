// The jetpack's hand controller (the paper's figure 6, the SAFER hand controller module) as
// bodies the fingers push: two toggles with a detent (PWR, MODE), the spring-return RTRN
// button, and the four-axis joystick (X displacement and rotations about Z, Y and X, spring-
// centred) with its attitude-hold button. Each element moves on one coordinate of its own
// (the joystick on four, in a chain); the housing is fixed in CCS.
//
// The grip points forward (+x), as on SAFER's hand controller, so that the paper's axes read
// naturally: pushing it moves X; turning it about Z moves the tip along Y (joy.y); about Y,
// the tip along Z (joy.z); twisting it about X is Rot (joy.rot).
//
// The panel's readings, what every component that has them declares (docs/interfaces.md), are
// named and described here once (kReadings).
#pragma once

#include <array>
#include <string_view>

#include "world/shapes.h"

namespace lifeline::world {

// The panel's readings, in the order every component declares them.
enum class Reading : int {
  pwr_switch,
  mode_switch,
  joy_x,
  joy_y,
  joy_z,
  joy_rot,
  aah_button,
  rtrn_button,
};
inline constexpr int kReadingCount = 8;

// Normalised, so that a physical hand and a script drive the panel logic alike: toggles and
// buttons in [0, 1] (0 off or out, 1 on or fully pressed), the joystick's axes in [-1, 1]
// (0 neutral).
struct ReadingDescription {
  std::string_view name;  // the variable's name
  std::string_view description;
};
inline constexpr std::array<ReadingDescription, kReadingCount> kReadings{{
    {"pwr_switch", "PWR toggle in [0,1]; on above 0.5"},
    {"mode_switch", "MODE toggle in [0,1]; TRAN above 0.5, ROT below"},
    {"joy.x", "joystick X, the grip pushed forward, in [-1,1]"},
    {"joy.y", "joystick Y, the grip turned about Z (tip toward +y), in [-1,1]"},
    {"joy.z", "joystick Z, the grip turned about Y (tip toward +z), in [-1,1]"},
    {"joy.rot", "joystick Rot, the grip twisted about X, in [-1,1]"},
    {"aah_button", "attitude-hold button on the grip in [0,1]; pressed above 0.5"},
    {"rtrn_button", "RTRN button in [0,1]; pressed above 0.5"},
}};
inline constexpr std::array<std::string_view, kReadingCount> kReadingNames{
    kReadings[0].name, kReadings[1].name, kReadings[2].name, kReadings[3].name,
    kReadings[4].name, kReadings[5].name, kReadings[6].name, kReadings[7].name};

// "joy.x"; "?" for a value outside the enumeration.
inline std::string_view reading_name(Reading r) {
  const int i = static_cast<int>(r);
  return i >= 0 && i < kReadingCount ? kReadings[static_cast<std::size_t>(i)].name : "?";
}

// The readings as named values.
struct PanelReadings {
  double pwr_switch = 0, mode_switch = 0, rtrn_button = 0, aah_button = 0;
  double joy_x = 0, joy_y = 0, joy_z = 0, joy_rot = 0;
};

// Where each reading of r lives, in Reading's order: for any struct with the readings' names
// as members (PanelReadings, a component's own inputs).
using ReadingRefs = std::array<double*, kReadingCount>;
template <class Readings>
ReadingRefs reading_refs(Readings& r) {
  return {&r.pwr_switch, &r.mode_switch, &r.joy_x,      &r.joy_y,
          &r.joy_z,      &r.joy_rot,     &r.aah_button, &r.rtrn_button};
}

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
  Reading reading;      // the reading it gives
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

// The readings the coordinates give.
PanelReadings panel_readings(const PanelParameters& p, const PanelVector& q);
// The inverse: the coordinates that give these readings (readings clamped to their ranges),
// for drawing the panel from readings alone.
PanelVector panel_coordinates(const PanelParameters& p, const PanelReadings& r);

// The rest position: toggles off (at their lower stops), buttons out, joystick neutral.
PanelVector panel_rest(const PanelParameters& p);

}  // namespace lifeline::world
