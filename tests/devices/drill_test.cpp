// devices: the drill a master hands over (drill.h): its JSON read as written, played exactly as
// the same events written as a script (script.h), and every error naming the event by index.
#include "drill.h"

#include <gtest/gtest.h>

#include <string>

namespace dv = lifeline::devices;

namespace {

// The DrillError's message for `json`, or "played".
std::string error_of(const std::string& json) {
  try {
    dv::parse_drill(json);
  } catch (const dv::DrillError& e) {
    return e.what();
  }
  return "played";
}

TEST(Drill, ReadsEveryKindOfEventAsWritten) {
  const auto events = dv::read_drill(
      R"([{"at": 1, "set": "pwr_switch", "to": true},
          {"at": 2.5, "press": "aah_button", "for": 0.3},
          {"at": 3, "move": "right.qd[6]", "to": -1.5708, "over": 0.6},
          {"at": 4, "move": "head.pitch", "to": -0.9},
          {"at": 5e0, "left": "reach rtrn_button"}])");
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0].action, dv::DrillAction::set);
  EXPECT_EQ(events[0].target, "pwr_switch");
  EXPECT_EQ(events[0].value, 1.0);
  EXPECT_EQ(events[1].action, dv::DrillAction::press);
  EXPECT_EQ(events[1].at, 2.5);
  EXPECT_EQ(events[1].value, 1.0);
  EXPECT_EQ(events[1].duration, 0.3);
  EXPECT_EQ(events[2].action, dv::DrillAction::move);
  EXPECT_EQ(events[2].target, "right.qd[6]");
  EXPECT_EQ(events[2].value, -1.5708);
  EXPECT_EQ(events[2].duration, 0.6);
  EXPECT_EQ(events[3].duration, 0.0);  // no "over": a jump
  EXPECT_EQ(events[4].action, dv::DrillAction::gesture);
  EXPECT_EQ(events[4].hand, dv::Hand::left);
  EXPECT_EQ(events[4].gesture, "reach rtrn_button");
  EXPECT_TRUE(dv::read_drill(" [ ] ").empty());
}

// The same drill as JSON and as a script's lines, gestures included: the same readings, hand
// targets and head angles at every time.
TEST(Drill, PlaysAsTheSameEventsWrittenAsAScript) {
  const dv::Script from_json = dv::parse_drill(
      R"([{"at": 0.5, "set": "pwr_switch", "to": 1},
          {"at": 1, "right": "flip mode_switch on"},
          {"at": 2.8, "right": "grasp joystick"},
          {"at": 4.3, "right": "deflect joy.x 1 over 0.4"},
          {"at": 5, "press": "rtrn_button", "for": 0.3},
          {"at": 5, "move": "left.qd[1]", "to": 0.2, "over": 1},
          {"at": 6, "move": "head.yaw", "to": 0.5, "over": 0.8}])");
  const dv::Script from_text = dv::parse_script(
      "0.5 pwr_switch 1\n"
      "1 right flip mode_switch on\n"
      "2.8 right grasp joystick\n"
      "4.3 right deflect joy.x 1 over 0.4\n"
      "5 rtrn_button 1 for 0.3\n"
      "5 left.qd[1] 0.2 over 1\n"
      "6 head.yaw 0.5 over 0.8\n",
      "drill.txt");
  ASSERT_EQ(from_json.moves.size(), from_text.moves.size());
  ASSERT_GT(from_json.moves.size(), 21u);  // the gestures' moves
  for (double t = 0; t < 8; t += 0.01) {
    EXPECT_EQ(dv::evaluate(from_json, t), dv::evaluate(from_text, t)) << t;
    const dv::HandTargets a = dv::evaluate_hands(from_json, t),
                          b = dv::evaluate_hands(from_text, t);
    EXPECT_EQ(a.qd, b.qd) << t;
    EXPECT_EQ(a.qd_dot, b.qd_dot) << t;
    EXPECT_EQ(dv::evaluate_head(from_json, t), dv::evaluate_head(from_text, t)) << t;
  }
}

// The script's rules, with the event's index (as the scenario's drill.script[K]) for its line.
TEST(Drill, ErrorsNameTheEventByIndex) {
  EXPECT_EQ(error_of(R"([{"at": 1, "set": "pwr_switch", "to": 1},
                         {"at": 2, "set": "jetpack", "to": 1}])"),
            "drill event 1: unknown reading 'jetpack' (valid: pwr_switch, mode_switch, joy.x, "
            "joy.y, joy.z, joy.rot, aah_button, rtrn_button)");
  EXPECT_EQ(error_of(R"([{"at": 1, "set": "pwr_switch", "to": 2}])"),
            "drill event 0: value 2 for pwr_switch out of range [0, 1]");
  EXPECT_EQ(error_of(R"([{"at": 1, "press": "aah_button", "for": 0}])"),
            "drill event 0: duration must be positive, got 0");
  EXPECT_EQ(error_of(R"([{"at": -1, "set": "pwr_switch", "to": 1}])"),
            "drill event 0: time must be non-negative, got -1");
  EXPECT_EQ(error_of(R"([{"at": 1, "move": "right.qd[22]", "to": 1}])"),
            "drill event 0: coordinate 'right.qd[22]' out of range (K = 1..21)");
  EXPECT_EQ(error_of(R"([{"at": 1, "move": "head.pitch", "to": 4, "over": 1}])"),
            "drill event 0: value 4 for head.pitch out of range [-pi, pi] rad");
  EXPECT_EQ(error_of(R"([{"at": 1, "right": "wave hello"}])"),
            "drill event 0: unknown gesture 'wave' (valid: reach, press, flip, grasp, deflect, "
            "release, push)");
  // Gestures chain: the one that starts too early names the one it collides with.
  EXPECT_EQ(error_of(R"([{"at": 1, "right": "flip pwr_switch on"},
                         {"at": 1.5, "right": "press rtrn_button"}])"),
            "drill event 1: gesture starts at 1.5 s, before the right hand's gesture of drill "
            "event 0 ends at 2.6 s");
  EXPECT_EQ(error_of(R"([{"at": 1, "right": "deflect joy.x 1"}])").substr(0, 15),
            "drill event 0: ");
}

// What a master should never send is refused too, by event or for the text as a whole.
TEST(Drill, RefusesWhatIsNotADrill) {
  EXPECT_EQ(error_of(R"([{"at": 1, "set": "pwr_switch"}])"), "drill event 0: missing 'to'");
  EXPECT_EQ(error_of(R"([{"set": "pwr_switch", "to": 1}])"), "drill event 0: missing 'at'");
  EXPECT_EQ(error_of(R"([{"at": 1}])"),
            "drill event 0: expected one of set, press, move, left or right");
  EXPECT_EQ(error_of(R"([{"at": 1, "set": "pwr_switch", "to": 1, "press": "aah_button"}])"),
            "drill event 0: expected one action, got 'set' and 'press'");
  EXPECT_EQ(error_of(R"([{"at": 1, "set": "pwr_switch", "to": 1, "for": 2}])"),
            "drill event 0: 'for' does not go with 'set'");
  EXPECT_EQ(error_of(R"([{"at": 1, "sett": "pwr_switch"}])"),
            "drill event 0: unknown key 'sett' (expected at, set, to, press, for, move, over, "
            "left or right)");
  EXPECT_EQ(error_of(R"([{"at": "1", "set": "pwr_switch", "to": 1}])"),
            "drill event 0: 'at' must be a number");
  EXPECT_EQ(error_of(R"([{"at": 1, "at": 2}])"), "drill event 0: key 'at' given twice");
  EXPECT_EQ(error_of(R"({"at": 1})"),
            "drill: not JSON at character 1: expected '[' (a drill is an array of events)");
  EXPECT_EQ(error_of(R"([{"at": 1, "set": "pwr_switch", "to": 1},])"),
            "drill: not JSON at character 42: expected '{' (an event is an object)");
  EXPECT_EQ(error_of(R"([{"at": 1e999}])"),
            "drill: not JSON at character 9: expected a string, a number, true or false");
  EXPECT_EQ(error_of("[] x"), "drill: not JSON at character 4: text after the array");
  EXPECT_EQ(error_of(R"([{"at": 1, "right": "flip \q"}])"),
            "drill: not JSON at character 28: an unknown escape in a string");
}

}  // namespace
