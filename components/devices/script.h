// The scripted operator: a timeline of panel readings, so a drill runs with no person and no
// hands. A script is plain text, one event a line:
//
//   # time [s]   reading       value   [for DURATION [s]]
//   1.0          pwr_switch    1
//   2.0          aah_button    1       for 0.3
//
// A reading holds its value from its time on; "for D" returns it to 0 at time + D (a press).
// Readings are the panel names of ICD.md: pwr_switch, mode_switch, joy.x, joy.y, joy.z,
// joy.rot, aah_button, rtrn_button. Plain text rather than YAML keeps the FMU free of a
// YAML library, and line numbers make errors precise.
//
// Hand targets move the same way, for a drill played through the hands (hand_dynamics):
//
//   # time [s]   coordinate    value   [over DURATION [s]]
//   0.5          right.qd[6]   -1.5708 over 0.6
//   0.5          right.qd[1]   0.21    over 0.6
//
// left.qd[K] and right.qd[K], K = 1..21 as ICD.md (1..3 in m, 4..21 in rad). A move goes
// linearly from wherever the target is at its time (also mid-way through an earlier move of
// the same coordinate, which it then replaces) to VALUE over DURATION; "over 0", or no
// "over", is a jump. The rate qd_dot[K] is the move's slope while it lasts and 0 otherwise.
// Every target starts at hand_rest(), so a connected hand holds still until it is moved.
//
// The head turns the same way, for the trainee's view (camera_rig, stereo_render):
//
//   # time [s]   angle         value [rad]   [over DURATION [s]]
//   11.0         head.pitch    -0.9          over 0.8     # look down at the hand controller
//
// head.yaw, head.pitch, head.roll of ICD.md, relative to the torso (R = Rz(yaw) Ry(pitch)
// Rx(roll), x forward, z toward the feet: a negative pitch looks down), each within [-pi, pi].
// A head move is minimum-jerk (below), as a head turns; it chains as a hand move does, and the
// head starts looking straight ahead (all 0).
//
// Gestures move a whole hand (all 21 targets) by inverse kinematics on the hand model
// (gestures.h), in minimum-jerk segments that start and end at rest:
//
//   # time [s]   hand    gesture
//   1.0          right   flip     pwr_switch on        # or off; also mode_switch
//   3.0          right   press    rtrn_button for 0.3  # or aah_button; "for" is the hold
//   5.0          right   reach    rtrn_button          # any element, or joystick
//   6.0          right   grasp    joystick
//   7.5          right   deflect  joy.x 1 over 0.5     # joy.x, joy.y, joy.z, joy.rot in [-1, 1]
//   8.5          right   release
//   10.0         right   push     joystick joy.x + for 1.0   # or -; also joy.y
//
// Their durations: reach 0.8 s (the index fingertip rises to a safe height above the panel,
// goes over, comes down 1 cm in front of the element); press 1.4 s plus the hold (reach, in
// past the cap's travel 0.3 s, hold, default 0.3 s, out 0.3 s); flip 1.6 s (reach behind the
// lever's tip, through it past the detent 0.5 s, up 0.3 s); grasp 1.4 s (reach over the grip
// with the palm flat above it, down with the thumb and the little finger either side of it,
// onto its sides 0.3 s, squeeze 0.3 s: each then pushes 10 N toward its axis); deflect
// "over D", default 0.5 s (the held grip carried to the axis' value, 0 back to neutral, the
// other axes kept); release 1.2 s (ease the squeeze and open 0.3 s, rise 0.3 s, back to
// hand_rest() 0.6 s); push 1.7 s plus the hold (the index fingertip, pointing down, reaches
// 1 cm behind the grip: for joy.x + on the -x side of its rear end, for - in front of its
// front end, for joy.y on its side below the AAH cap; in 0.3 s, pushing it along the axis past
// its full travel; hold, "for D", default 0.3 s; out 0.3 s; up 0.3 s, the grip springing back
// to neutral). Each gesture starts where the hand's targets are at its time, so gestures
// chain; a gesture of a hand must not start before that hand's previous gesture has ended,
// deflect needs a grasp before it, and reach, press, flip, grasp and push need the hand free
// (released). Played through hand_dynamics' hands, a grasped axis goes past 0.75 of its travel
// on all eight deflections with the others under 0.5 (tests/devices/gestures_test.cpp).
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "world/panel.h"

namespace lifeline::devices {

// The panel's readings (world/panel.h).
using Reading = world::Reading;
constexpr int reading_count = world::kReadingCount;

// The name of a reading ("joy.x", world::reading_name), and the reverse lookup (false if
// unknown).
using world::reading_name;
bool parse_reading(std::string_view name, Reading& out);

struct ScriptEvent {
  double time = 0;  // s
  Reading reading{};
  double value = 0;
  double duration = 0;  // s; 0 = hold, > 0 = back to 0 at time + duration
  int line = 0;         // 1-based line in the source text
};

// Hand targets: ICD.md's left.qd[1..21] and right.qd[1..21].
enum class Hand : int { left, right };
inline constexpr int kHands = 2;
inline constexpr int kHandCoordinates = 21;

// The ICD prefix of a hand's targets ("left.qd"), and the parse of "right.qd[7]" into its hand
// and 0-based coordinate (false if the name is not one).
std::string_view hand_prefix(Hand hand);
bool parse_hand_coordinate(std::string_view name, Hand& hand, int& coordinate);

// Where the targets start: world's neutral pose (world/hand.h, neutral_pose), away from the
// panel with the fingers slightly curled, where hand_dynamics' hands start too.
double hand_rest(Hand hand, int coordinate);  // coordinate 0-based

// How a move goes from `from` to `to`: at a constant rate, or minimum-jerk (s = 10 u^3 -
// 15 u^4 + 6 u^5 of the elapsed fraction u: rate and acceleration 0 at both ends), which the
// gestures use so that the PD-driven hand is never kicked.
enum class HandProfile { linear, minimum_jerk };

struct HandMove {
  double time = 0;  // s
  Hand hand{};
  int coordinate = 0;   // 0-based: q[coordinate + 1] of ICD.md
  double from = 0;      // where the target is at `time` (parse_script fills it in)
  double to = 0;        // m or rad
  double duration = 0;  // s; 0 = jump
  int line = 0;         // 1-based line in the source text
  HandProfile profile = HandProfile::linear;
};

// A turn of the head: head.yaw (axis 0), head.pitch (1) or head.roll (2).
inline constexpr int kHeadAngles = 3;
struct HeadMove {
  double time = 0;  // s
  int axis = 0;
  double from = 0;      // where the angle is at `time` (parse_script fills it in)
  double to = 0;        // rad
  double duration = 0;  // s; 0 = jump
  int line = 0;
  HandProfile profile = HandProfile::minimum_jerk;
};

struct Script {
  std::vector<ScriptEvent> events;   // in time order (stable for equal times)
  std::vector<HandMove> moves;       // in time order (stable for equal times)
  std::vector<HeadMove> head_moves;  // in time order (stable for equal times)
};

// Thrown with "SOURCE:LINE: message" (SOURCE is the file name or label given).
struct ScriptError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Script parse_script(std::string_view text, std::string_view source_name);
Script load_script(const std::string& path);  // ScriptError also for an unreadable file

using PanelReadings = std::array<double, reading_count>;

// The readings at time t: a pure function of t, so state save/restore needs no cursor.
PanelReadings evaluate(const Script& script, double t);

struct HandTargets {
  std::array<std::array<double, kHandCoordinates>, kHands> qd{};      // m, rad
  std::array<std::array<double, kHandCoordinates>, kHands> qd_dot{};  // m/s, rad/s
};

// The hand targets at time t, also a pure function of t. Wants script.moves in time order
// with `from` filled in (as parse_script leaves them). Allocates nothing.
HandTargets evaluate_hands(const Script& script, double t);

// The head's angles (yaw, pitch, roll) at time t, rad. Allocates nothing.
std::array<double, kHeadAngles> evaluate_head(const Script& script, double t);

// The ICD name of a head angle ("head.pitch"), and the reverse lookup (false if unknown).
std::string_view head_angle_name(int axis);
bool parse_head_angle(std::string_view name, int& axis);

}  // namespace lifeline::devices
