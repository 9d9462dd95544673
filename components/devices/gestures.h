// The scripted operator's gestures (press, flip, grasp, deflect, ...) turned into hand targets
// q_d by damped least-squares inverse kinematics on world's hand model and minimum-jerk key
// poses that avoid the panel; docs/operator.md, "How a gesture is planned".
#pragma once

#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "script.h"
#include "world/hand_model.h"
#include "world/panel.h"

namespace lifeline::devices {

// ---- Inverse kinematics ------------------------------------------------------------------

// A point fixed in a body (body frame) that should come to `target` (CCS).
struct PointGoal {
  int body = 0;
  world::Vec3 point_in_body = world::Vec3::Zero();
  world::Vec3 target = world::Vec3::Zero();
  double weight = 1.0;
};

struct IkSettings {
  int max_iterations = 300;    // the fixed cap
  int polish_iterations = 30;  // the last ones without the posture term, for the 1e-5 m goal
  double tolerance = 1e-5;     // m, on every goal point
  double damping = 1e-3;       // lambda of (J J^T + lambda^2 I)
  double posture_gain = 0.3;   // per iteration, toward the posture, in the null space
  double max_step = 0.05;      // m or rad per iteration per coordinate
};

struct IkResult {
  world::JointVector q = world::JointVector::Zero();
  double error = 0;  // m, the largest distance of a goal point from its target
  int iterations = 0;
  bool converged = false;
};

// Solves for q from `start`, the finger joints kept within their limits, the null space drawn
// toward `posture`. At most 8 goals.
IkResult solve_ik(const world::HandModel& model, std::span<const PointGoal> goals,
                  const world::JointVector& posture, const world::JointVector& start,
                  const IkSettings& settings = {});

// The fingertip of a finger (0 thumb .. 4 little): its distal phalanx's end, the centre of the
// capsule's cap, in the distal body's frame; and the body.
int fingertip_body(int finger);
world::Vec3 fingertip_in_body(int finger);
world::Vec3 fingertip(const world::HandModel& model, const world::JointVector& q, int finger);
// Where the fingertip points (the distal phalanx's x in CCS).
world::Vec3 fingertip_direction(const world::HandModel& model, const world::JointVector& q,
                                int finger);

// The two goals that put `finger`'s tip at `tip` pointing along `direction` (unit): the tip,
// and the distal phalanx's joint one phalanx length behind it.
std::array<PointGoal, 2> fingertip_goals(int finger, const world::Vec3& tip,
                                         const world::Vec3& direction);

// ---- Gestures ----------------------------------------------------------------------------

enum class GestureKind { reach, press, flip, grasp, deflect, release, push };

// What a script line asks of a hand.
struct Gesture {
  double time = 0;  // s
  Hand hand = Hand::right;
  GestureKind kind = GestureKind::reach;
  Reading element = Reading::pwr_switch;  // reach/press/flip: the element; deflect/push: axis
  bool joystick = false;                  // reach joystick / grasp joystick
  double value = 0;     // flip: 1 on, 0 off; deflect: the axis' value; push: +1 or -1
  double duration = 0;  // press, push: the hold; deflect: the move (s)
  int line = 0;
};

// How long each takes (s), documented in script.h.
inline constexpr double kReachSeconds = 0.8;     // rise 0.3, over 0.3, down 0.2
inline constexpr double kPushSeconds = 0.3;      // press: in, and again out
inline constexpr double kHoldSeconds = 0.3;      // press: default hold
inline constexpr double kFlipSeconds = 0.5;      // flip: through the lever
inline constexpr double kWithdrawSeconds = 0.3;  // flip: up and clear
inline constexpr double kCloseSeconds = 0.3;     // grasp: the tips come onto the grip
inline constexpr double kSqueezeSeconds = 0.3;   // grasp: the squeeze rises
inline constexpr double kDeflectSeconds = 0.5;   // deflect: default
inline constexpr double kEaseSeconds = 0.2;      // release: the squeeze falls (then open 0.1)
inline constexpr double kReleaseSeconds = 1.2;   // ease and open 0.3, rise 0.3, to neutral 0.6
// push: reach 0.8, in kPushSeconds, the hold, out kPushSeconds, up kWithdrawSeconds.

// How hard a grasp squeezes the grip: the force of each of the thumb and the little finger
// toward the grip's axis (gestures.cpp, squeezed()).
inline constexpr double kGripForce = 10.0;  // N

// Where a hand is between gestures: its last key pose and what it holds.
struct HandState {
  world::JointVector q = world::JointVector::Zero();
  bool holding = false;
  // While holding: the pose touching the grip at rest (without the squeeze), and the commanded
  // grip coordinates (kJoyX .. kJoyRot of world::PanelVector).
  world::JointVector grasp = world::JointVector::Zero();
  world::PanelVector grip = world::PanelVector::Zero();
};

HandState rest_state(Hand hand);

// Thrown for a gesture that cannot be planned (deflect without a grasp, an unreachable
// target); the script parser adds SOURCE:LINE.
struct GestureError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The moves of one gesture from `state` (updated to where the gesture leaves the hand): every
// coordinate of the hand, minimum-jerk, `from` filled in. The end time is returned.
double plan_gesture(const Gesture& g, HandState& state, std::vector<HandMove>& moves);

// How long a gesture takes.
double gesture_duration(const Gesture& g);

}  // namespace lifeline::devices
