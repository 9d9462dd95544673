// The scripted operator: a timeline of panel readings, hand-coordinate moves, head turns and
// gestures, from devices' own text grammar (source: script:FILE) or from a scenario's drill
// events. The grammar and every gesture's timing: docs/operator.md, "The script format".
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

// Hand targets: docs/interfaces.md's left.qd[1..21] and right.qd[1..21].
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
  int coordinate = 0;   // 0-based: q[coordinate + 1] of docs/interfaces.md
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

// Thrown with "SOURCE:LINE: message" (SOURCE is the file name or label given), or
// "SOURCE: message" for the text as a whole.
struct ScriptError : std::runtime_error {
  ScriptError(std::string_view source, int line, const std::string& message);
  int line = 0;         // 1-based; 0 for the text as a whole
  std::string message;  // without the place
};

Script parse_script(std::string_view text, std::string_view source_name);
Script load_script(const std::string& path);  // ScriptError also for an unreadable file

// A drill as a master hands it over (drill.h reads it from the `drill` parameter): the events
// of a scenario's drill (docs/scenario-format.md), in its order, each with the fields it wrote.
enum class DrillAction { set, press, move, gesture };
struct DrillEvent {
  double at = 0;  // s
  DrillAction action = DrillAction::set;
  std::string target;   // set, press: a panel reading; move: a hand coordinate or head angle
  double value = 0;     // set's and move's "to" (a press is 1)
  double duration = 0;  // s; press's "for", move's "over" (0 jumps)
  Hand hand{};          // a gesture's
  std::string gesture;  // a gesture's words, as after the hand in a script line
};

// Thrown with "drill event K: message", K the event's 0-based position in the drill (as the
// scenario's drill.script[K]), or "drill: message" (event -1) for the drill as a whole.
struct DrillError : std::runtime_error {
  DrillError(int event, const std::string& message);
  int event = -1;
  std::string message;  // without the place
};

// The script of a drill: every event checked by the rules of a script line, the gestures
// chained as a script's are.
Script drill_script(const std::vector<DrillEvent>& drill);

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
