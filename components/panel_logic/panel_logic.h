// The jetpack's hand controller of section 5: PWR, MODE (ROT/TRAN), the four-axis joystick
// of Table 1, automatic attitude hold by the relay law with dead zone (13), and automatic
// return (14). Plain C++: no FMI here.
//
// The controller is a direct-feedthrough block: commands() is a pure function of the
// committed state and the current inputs, so a master may read the commands at time t right
// after setting the inputs at t. commit() latches button press edges at the end of a step.
#pragma once

#include <Eigen/Geometry>

namespace lifeline::panel_logic {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

enum class Mode : int { rot = 0, tran = 1 };

struct Parameters {
  double thrust = 14.24;                 // N, F = 4f per axis
  Vec3 torque_max{2.0, 2.0, 2.0};        // N m, T_x, T_y, T_z
  double aah_deadband = 0.0087266;       // rad/s, epsilon of (13) (0.5 deg/s)
  Vec3 rtrn_target = Vec3::Zero();       // m, r_d in WCS
  double rtrn_speed = 0.2;               // m/s, v_r of (14)
  double rtrn_radius = 1.0;              // m, l of (14)
  double rtrn_tolerance = 0.02;          // m/s, chi of (14)
  double joy_threshold = 0.5;            // deflection that counts as "+" or "-"
};

// Throws std::invalid_argument naming the offending parameter.
void validate(const Parameters& p);

struct Inputs {
  double pwr_switch = 0, mode_switch = 0;            // toggles in [0, 1]
  double joy_x = 0, joy_y = 0, joy_z = 0, joy_rot = 0;  // joystick axes in [-1, 1]
  double aah_button = 0, rtrn_button = 0;            // buttons in [0, 1], pressed above 0.5
  Vec3 r = Vec3::Zero(), v = Vec3::Zero();           // sensors, WCS
  Quat q = Quat::Identity();                         // LCS -> WCS
  Vec3 omega = Vec3::Zero();                         // LCS
};

// What the controller remembers between steps.
struct State {
  bool aah_engaged = false;
  bool rtrn_engaged = false;
  bool aah_button_was_down = false;
  bool rtrn_button_was_down = false;
};

struct Commands {
  Vec3 force = Vec3::Zero();   // N, LCS, each in {-F, 0, F}
  Vec3 torque = Vec3::Zero();  // N m, LCS, each in {-T, 0, T}
  bool powered = false;
  Mode mode = Mode::rot;
  bool aah_active = false;     // attitude hold acting (its own button, or as part of return)
  bool rtrn_active = false;
  int thrusters_on = 0;        // 4 per translation axis, 2 per rotation axis firing
};

// Pure: the commands for the current inputs, given the state committed at the last step.
Commands commands(const Parameters& p, const State& s, const Inputs& u);

// End of a step: act on press edges (not levels), power-off disengagement.
void commit(const Parameters& p, State& s, const Inputs& u);

}  // namespace lifeline::panel_logic
