// devices: the scripted operator's gestures. The inverse kinematics puts a fingertip where it
// is asked (checked by forward kinematics) within the joints' limits; the planned targets are
// smooth; and, the real check, each gesture played through the physical hands
// (hand_dynamics::Scene at 1 ms, the script's q_d and qd_dot as the PD targets) operates the
// panel: the reading it targets goes over, the others do not, and the glove does not sink in.
#include "gestures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "scene.h"
#include "script.h"
#include "world/hand.h"
#include "world/kinematics.h"
#include "world/panel.h"

namespace dv = lifeline::devices;
namespace hd = lifeline::hand_dynamics;
namespace world = lifeline::world;
using world::JointVector;
using world::Vec3;

namespace {

constexpr int kIndex = 1;

// The index fingertip by forward kinematics alone, independent of the solver's own bookkeeping.
Vec3 index_tip(const world::HandModel& model, const JointVector& q) {
  world::HandKinematics d;
  d.q = q;
  world::forward_kinematics(model, d);
  const int distal = world::finger_body(kIndex, 2);
  return world::body_point(d, distal,
                           Vec3(world::eva_glove_hand().fingers[1].phalanges[2].length, 0, 0));
}

Vec3 index_direction(const world::HandModel& model, const JointVector& q) {
  world::HandKinematics d;
  d.q = q;
  world::forward_kinematics(model, d);
  return world::body_rotation(d, world::finger_body(kIndex, 2)).col(0);
}

void expect_within_limits(const world::HandModel& model, const JointVector& q) {
  for (int i = 0; i < world::kDof; ++i) {
    EXPECT_GE(q[i], model.body(i).lower_limit) << model.body(i).name;
    EXPECT_LE(q[i], model.body(i).upper_limit) << model.body(i).name;
  }
}

// ---- Inverse kinematics ------------------------------------------------------------------

TEST(GestureIk, PutsTheFingertipOnTargetPointingAlongTheApproach) {
  const world::HandModel model = world::make_hand(world::Side::right);
  JointVector posture = JointVector::Zero();
  posture[5] = -1.5708;
  for (int i = world::kBaseDof; i < world::kDof; ++i) posture[i] = 0.3;
  const JointVector start = world::neutral_pose(world::Side::right);
  struct Case {
    Vec3 tip, direction;
  };
  const Case cases[] = {
      {Vec3(0.29, 0.0, 0.17), Vec3::UnitZ()},
      {Vec3(0.25, -0.08, 0.16), Vec3::UnitZ()},
      {Vec3(0.35, 0.10, 0.10), Vec3(1, 0, 1).normalized()},
      {Vec3(0.20, 0.20, 0.05), Vec3::UnitX()},
  };
  for (const Case& c : cases) {
    const auto goals = dv::fingertip_goals(kIndex, c.tip, c.direction);
    const dv::IkResult r = dv::solve_ik(model, goals, posture, start);
    EXPECT_TRUE(r.converged);
    EXPECT_LT((index_tip(model, r.q) - c.tip).norm(), 1e-3);
    EXPECT_GT(index_direction(model, r.q).dot(c.direction), std::cos(0.02));
    expect_within_limits(model, r.q);
  }
}

// A posture outside the finger joints' limits is clamped, and the goals are still met.
TEST(GestureIk, KeepsTheFingersWithinTheirLimits) {
  const world::HandModel model = world::make_hand(world::Side::left);
  JointVector posture = JointVector::Zero();
  for (int i = world::kBaseDof; i < world::kDof; ++i) posture[i] = i % 2 == 0 ? 3.0 : -3.0;
  const Vec3 tip(0.28, -0.1, 0.12);
  const auto goals = dv::fingertip_goals(kIndex, tip, Vec3::UnitZ());
  const dv::IkResult r =
      dv::solve_ik(model, goals, posture, world::neutral_pose(world::Side::left));
  EXPECT_TRUE(r.converged);
  EXPECT_LT((index_tip(model, r.q) - tip).norm(), 1e-3);
  expect_within_limits(model, r.q);
  // Deterministic: the same question, the same answer.
  const dv::IkResult again =
      dv::solve_ik(model, goals, posture, world::neutral_pose(world::Side::left));
  EXPECT_EQ(again.q, r.q);
}

// ---- Script and smoothness ---------------------------------------------------------------

constexpr const char* kAllGestures =
    "0.2  right flip    pwr_switch on\n"
    "2.0  right flip    mode_switch on\n"
    "3.8  right press   rtrn_button for 0.3\n"
    "5.6  right press   aah_button\n"
    "7.4  right grasp   joystick\n"
    "8.8  right deflect joy.x 1\n"
    "9.5  right deflect joy.x 0\n"
    "10.2 right release\n";

TEST(GestureScript, TargetsAreSmooth) {
  const dv::Script script = dv::parse_script(kAllGestures, "gestures.txt");
  ASSERT_FALSE(script.moves.empty());
  constexpr double dt = 1e-4;
  dv::HandTargets before = dv::evaluate_hands(script, 0.0);
  double worst_jump = 0, worst_rate_jump = 0, worst_rate_error = 0;
  for (int k = 1; k <= 120000; ++k) {
    const dv::HandTargets now = dv::evaluate_hands(script, k * dt);
    for (int c = 0; c < dv::kHandCoordinates; ++c) {
      const double dq = now.qd[1][c] - before.qd[1][c];
      worst_jump = std::max(worst_jump, std::abs(dq));
      worst_rate_jump = std::max(worst_rate_jump, std::abs(now.qd_dot[1][c] - before.qd_dot[1][c]));
      // The rate is the position's derivative (midpoint rule).
      worst_rate_error = std::max(
          worst_rate_error, std::abs(dq / dt - 0.5 * (now.qd_dot[1][c] + before.qd_dot[1][c])));
      EXPECT_EQ(now.qd[0][c], dv::hand_rest(dv::Hand::left, c));
    }
    before = now;
  }
  std::printf("smooth: largest step %.2e in 0.1 ms, rate step %.2e, rate error %.2e\n", worst_jump,
              worst_rate_jump, worst_rate_error);
  EXPECT_LT(worst_jump, 1.5e-3);     // no jump: under 15 rad/s or m/s anywhere
  EXPECT_LT(worst_rate_jump, 2e-2);  // the rate continuous too (minimum jerk)
  EXPECT_LT(worst_rate_error, 1e-2);
  // Ends at rest.
  const dv::HandTargets end = dv::evaluate_hands(script, 12.0);
  for (int c = 0; c < dv::kHandCoordinates; ++c) {
    EXPECT_NEAR(end.qd[1][c], dv::hand_rest(dv::Hand::right, c), 1e-12);
    EXPECT_EQ(end.qd_dot[1][c], 0.0);
  }
}

std::string error_of(const std::string& text) {
  try {
    dv::parse_script(text, "g.txt");
  } catch (const dv::ScriptError& e) {
    return e.what();
  }
  return "parsed";
}

TEST(GestureScript, ErrorsNameTheLine) {
  EXPECT_EQ(error_of("1 right wave\n"),
            "g.txt:1: unknown gesture 'wave' (valid: reach, press, flip, grasp, deflect, release, "
            "push)");
  EXPECT_EQ(error_of("\n1 left flip rtrn_button on\n"),
            "g.txt:2: cannot flip 'rtrn_button' (valid: pwr_switch, mode_switch)");
  EXPECT_EQ(error_of("1 right flip pwr_switch up\n"), "g.txt:1: expected 'on' or 'off', got 'up'");
  EXPECT_EQ(error_of("1 right press pwr_switch\n"),
            "g.txt:1: cannot press 'pwr_switch' (valid: rtrn_button, aah_button)");
  EXPECT_EQ(error_of("1 right deflect joy.x 2\n"),
            "g.txt:1: value 2 for joy.x out of range [-1, 1]");
  EXPECT_EQ(error_of("1 right deflect joy.x 1\n"),
            "g.txt:1: deflect needs the joystick held: grasp joystick first");
  EXPECT_EQ(error_of("1 right press rtrn_button for 0.3 now\n"), "g.txt:1: trailing garbage 'now'");
  EXPECT_EQ(
      error_of("1 right press rtrn_button\n2 right release\n"),
      "g.txt:2: gesture starts at 2 s, before the right hand's gesture of line 1 ends at 2.7 s");
  EXPECT_EQ(error_of("1 right grasp joystick\n3 right press rtrn_button\n"),
            "g.txt:2: the hand holds the joystick: release it first");
  EXPECT_EQ(error_of("1 right\n"),
            "g.txt:1: missing gesture after 'right' (reach, press, flip, grasp, deflect, release, "
            "push)");
  EXPECT_EQ(error_of("1 right push rtrn_button joy.x +\n"),
            "g.txt:1: cannot push 'rtrn_button' (valid: joystick)");
  EXPECT_EQ(error_of("1 right push joystick joy.z +\n"),
            "g.txt:1: cannot push the joystick along 'joy.z' (valid: joy.x, joy.y)");
  EXPECT_EQ(error_of("1 right push joystick joy.x 1\n"), "g.txt:1: expected '+' or '-', got '1'");
  EXPECT_EQ(error_of("\n\n1 right push joystick joy.x\n"),
            "g.txt:3: missing '+' or '-' after the axis");
  EXPECT_EQ(error_of("1 right push joystick joy.y - for 0\n"),
            "g.txt:1: duration must be positive, got 0");
}

TEST(GestureScript, DurationsAreAsDocumented) {
  dv::Gesture g;
  g.kind = dv::GestureKind::press;
  g.duration = 0.3;
  EXPECT_DOUBLE_EQ(dv::gesture_duration(g), 1.7);
  g.kind = dv::GestureKind::flip;
  EXPECT_DOUBLE_EQ(dv::gesture_duration(g), 1.6);
  g.kind = dv::GestureKind::reach;
  EXPECT_DOUBLE_EQ(dv::gesture_duration(g), 0.8);
  g.kind = dv::GestureKind::grasp;
  EXPECT_DOUBLE_EQ(dv::gesture_duration(g), 1.4);
  g.kind = dv::GestureKind::release;
  EXPECT_DOUBLE_EQ(dv::gesture_duration(g), 1.2);
  g.kind = dv::GestureKind::push;
  g.duration = 1.0;
  EXPECT_DOUBLE_EQ(dv::gesture_duration(g), 2.7);
}

// ---- Played through the physical hands ---------------------------------------------------

// The readings of a run, step by step.
struct Played {
  std::vector<double> t;
  std::vector<world::PanelReadings> readings;
  double deepest = 0;

  // The extremes of a reading over [from, to).
  double max(double world::PanelReadings::*r, double from, double to) const {
    double m = -1e9;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= from && t[i] < to) m = std::max(m, readings[i].*r);
    return m;
  }
  double min(double world::PanelReadings::*r, double from, double to) const {
    double m = 1e9;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= from && t[i] < to) m = std::min(m, readings[i].*r);
    return m;
  }
  const world::PanelReadings& at(double time) const {
    const auto i = static_cast<std::size_t>(std::lround(time / 1e-3)) - 1;
    return readings[std::min(i, readings.size() - 1)];
  }
};

// Every step is also shown to `observe` (time, model, data) when one is given.
using Observer = std::function<void(double, const hd::SceneModel&, const hd::SceneData&)>;

Played play(const std::string& text, double seconds, const Observer& observe = nullptr) {
  const dv::Script script = dv::parse_script(text, "drill.txt");
  static const hd::SceneModel model;
  hd::SceneData data;
  const auto targets = [&](double time) {
    const dv::HandTargets h = dv::evaluate_hands(script, time);
    for (int s = 0; s < 2; ++s)
      for (int k = 0; k < world::kDof; ++k) {
        data.q_desired[s][k] = h.qd[s][k];
        data.qd_desired[s][k] = h.qd_dot[s][k];
      }
  };
  targets(0.0);
  hd::reset(model, data);
  Played run;
  const int steps = static_cast<int>(std::lround(seconds / model.settings.dt));
  for (int k = 1; k <= steps; ++k) {
    const double time = k * model.settings.dt;
    targets(time);
    hd::step(model, data);
    run.t.push_back(time);
    run.readings.push_back(world::panel_readings(model.panel, data.panel_q));
    run.deepest = std::max(run.deepest, data.max_penetration);
    if (observe) observe(time, model, data);
  }
  return run;
}

using R = world::PanelReadings;
constexpr double R::*kAll[] = {&R::pwr_switch, &R::mode_switch, &R::rtrn_button, &R::aah_button,
                               &R::joy_x,      &R::joy_y,       &R::joy_z,       &R::joy_rot};
constexpr const char* kNames[] = {"pwr",   "mode",  "rtrn",  "aah",
                                  "joy.x", "joy.y", "joy.z", "joy.rot"};

void report(const char* what, const Played& run) {
  std::printf("%-16s deepest %.2f mm |", what, 1e3 * run.deepest);
  for (int i = 0; i < 8; ++i)
    std::printf(" %s [%.2f, %.2f]", kNames[i], run.min(kAll[i], 0, 1e9), run.max(kAll[i], 0, 1e9));
  std::printf("\n");
}

// Every reading but `targets` stays under the panel logic's 0.5 throughout.
void expect_untouched(const Played& run, std::initializer_list<double R::*> targets) {
  for (int i = 0; i < 8; ++i) {
    if (std::find(targets.begin(), targets.end(), kAll[i]) != targets.end()) continue;
    EXPECT_LT(run.max(kAll[i], 0, 1e9), 0.5) << kNames[i];
    EXPECT_GT(run.min(kAll[i], 0, 1e9), -0.5) << kNames[i];
  }
}

constexpr double kMaxPenetration = 0.0015;  // m

TEST(GesturesOnThePanel, FlipPwrOnStaysOn) {
  const Played run = play("0.2 right flip pwr_switch on\n", 2.5);
  report("flip pwr on", run);
  EXPECT_GE(run.at(1.8).pwr_switch, 0.5);
  EXPECT_GE(run.min(&R::pwr_switch, 1.8, 2.5), 0.95);  // the hand gone, the detent holds
  expect_untouched(run, {&R::pwr_switch});
  EXPECT_LT(run.deepest, kMaxPenetration);
}

TEST(GesturesOnThePanel, FlipModeOnStaysOn) {
  const Played run = play("0.2 right flip mode_switch on\n", 2.5);
  report("flip mode on", run);
  EXPECT_GE(run.min(&R::mode_switch, 1.8, 2.5), 0.95);
  expect_untouched(run, {&R::mode_switch});
  EXPECT_LT(run.deepest, kMaxPenetration);
}

TEST(GesturesOnThePanel, FlipOnThenOff) {
  const Played run = play("0.2 right flip pwr_switch on\n2.0 right flip pwr_switch off\n", 4.0);
  report("flip pwr on/off", run);
  EXPECT_GE(run.min(&R::pwr_switch, 1.8, 2.8), 0.95);
  EXPECT_LE(run.max(&R::pwr_switch, 3.6, 4.0), 0.05);
  expect_untouched(run, {&R::pwr_switch});
  EXPECT_LT(run.deepest, kMaxPenetration);
}

TEST(GesturesOnThePanel, PressRtrn) {
  // Reach 0.2-1.0, in 1.0-1.3, hold 1.3-1.6, out 1.6-1.9.
  const Played run = play("0.2 right press rtrn_button for 0.3\n", 2.5);
  report("press rtrn", run);
  EXPECT_GT(run.min(&R::rtrn_button, 1.3, 1.6), 0.5);
  EXPECT_LT(run.max(&R::rtrn_button, 2.0, 2.5), 0.05);
  expect_untouched(run, {&R::rtrn_button});
  EXPECT_LT(run.deepest, kMaxPenetration);
}

TEST(GesturesOnThePanel, PressAah) {
  const Played run = play("0.2 right press aah_button for 0.3\n", 2.5);
  report("press aah", run);
  EXPECT_GT(run.min(&R::aah_button, 1.3, 1.6), 0.5);
  EXPECT_LT(run.max(&R::aah_button, 2.0, 2.5), 0.05);
  // The grip the cap sits on tilts under the press (joy.z); it is the panel's spring, not the
  // gesture's aim, and it springs back.
  expect_untouched(run, {&R::aah_button, &R::joy_z});
  EXPECT_NEAR(run.at(2.5).joy_z, 0.0, 0.05);
  EXPECT_LT(run.deepest, kMaxPenetration);
}

// SAFER's hand controller has the joystick for the right hand and the switches for the left:
// the left hand flips PWR and MODE and presses RTRN, each staying set (or springing back) once
// the hand is gone, and nothing else moves.
TEST(GesturesOnThePanel, LeftHandWorksTheSwitchesAndRtrn) {
  const Played run = play(
      "0.2 left flip pwr_switch on\n2.0 left flip mode_switch on\n4.0 left press rtrn_button\n",
      6.5);
  report("left hand", run);
  EXPECT_GE(run.min(&R::pwr_switch, 1.8, 6.5), 0.95);
  EXPECT_GE(run.min(&R::mode_switch, 3.6, 6.5), 0.95);
  EXPECT_GT(run.min(&R::rtrn_button, 5.1, 5.4), 0.5);
  EXPECT_LT(run.max(&R::rtrn_button, 5.9, 6.5), 0.05);
  expect_untouched(run, {&R::pwr_switch, &R::mode_switch, &R::rtrn_button});
  EXPECT_LT(run.deepest, kMaxPenetration);
}

struct Deflection {
  const char* axis;
  double value;
  double R::*reading;
};

class GraspAndDeflect : public ::testing::TestWithParam<Deflection> {};

// Grasp 0.2-1.6, deflect 1.6-2.1, held to 2.4, back 2.4-2.9, release 3.0-4.2: the palm flat
// over the grip, the thumb and the little finger squeezing its sides. The grip is carried only
// by the fingers' contact forces and their friction, so the axis must go well past the panel
// logic's 0.5 (three quarters of its travel) while every other axis stays under 0.5.
TEST_P(GraspAndDeflect, TakesTheAxisOverAndReturns) {
  const Deflection& d = GetParam();
  const std::string text = "0.2 right grasp joystick\n1.6 right deflect " + std::string(d.axis) +
                           " " + std::to_string(d.value) + "\n2.4 right deflect " + d.axis +
                           " 0\n3.0 right release\n";
  const Played run = play(text, 4.8);
  report((std::string("deflect ") + d.axis + (d.value > 0 ? " +" : " -")).c_str(), run);
  if (d.value > 0)
    EXPECT_GT(run.min(d.reading, 2.1, 2.4), 0.75);
  else
    EXPECT_LT(run.max(d.reading, 2.1, 2.4), -0.75);
  EXPECT_NEAR(run.at(4.8).*d.reading, 0.0, 0.05);
  expect_untouched(run, {d.reading});
  EXPECT_LT(run.deepest, kMaxPenetration);
}

// The squeeze is a force: held at rest, the thumb's and the little finger's tips each press
// the grip with about kGripForce (the normal impulses of the contact rows, per step), and
// with nearly the same force, which is why closing the hand leaves the grip where it is.
TEST(GraspAndHold, SqueezesWithEqualForcesOfTheSetSize) {
  const int thumb = 2 + world::kPhalangesPerFinger * 0 + 2;   // the distal capsules (world/hand.h)
  const int little = 2 + world::kPhalangesPerFinger * 4 + 2;  //   of thumb and little finger
  double force[2] = {0, 0};
  int samples = 0;
  play("0.2 right grasp joystick\n", 2.5,
       [&](double time, const hd::SceneModel& model, const hd::SceneData& data) {
         if (time <= 2.0) return;  // the grasp ends at 1.6 s; held still from 2.0 s
         for (int r = 0; r < data.rows; ++r) {
           const hd::RowKey& key = data.constraints.key[r];
           if (key.kind != hd::ConstraintKind::contact_normal || key.hand != 1 ||
               key.b != world::kGrip)
             continue;
           const double impulse = data.constraints.impulse[r];
           if (key.a == thumb) force[0] += impulse / model.settings.dt;
           if (key.a == little) force[1] += impulse / model.settings.dt;
         }
         ++samples;
       });
  force[0] /= samples;
  force[1] /= samples;
  std::printf("held: thumb %.2f N, little finger %.2f N (set %.1f N)\n", force[0], force[1],
              dv::kGripForce);
  for (const double f : force) EXPECT_NEAR(f, dv::kGripForce, 0.25 * dv::kGripForce);
  EXPECT_NEAR(force[0], force[1], 0.1 * dv::kGripForce);
}

std::string deflection_name(const ::testing::TestParamInfo<Deflection>& p) {
  return std::string(p.param.axis).substr(4) + (p.param.value > 0 ? "_plus" : "_minus");
}

INSTANTIATE_TEST_SUITE_P(
    Axes, GraspAndDeflect,
    ::testing::Values(Deflection{"joy.x", 1, &R::joy_x}, Deflection{"joy.x", -1, &R::joy_x},
                      Deflection{"joy.y", 1, &R::joy_y}, Deflection{"joy.y", -1, &R::joy_y},
                      Deflection{"joy.z", 1, &R::joy_z}, Deflection{"joy.z", -1, &R::joy_z},
                      Deflection{"joy.rot", 1, &R::joy_rot},
                      Deflection{"joy.rot", -1, &R::joy_rot}),
    deflection_name);

struct PushCase {
  const char* axis;
  const char* sign;
  double R::*reading;
};

class PushJoystick : public ::testing::TestWithParam<PushCase> {};

// The one-finger push: reach 0.2-1.0, in 1.0-1.3, held 1.3-2.3, out 2.3-2.6, up 2.6-2.9. The
// axis goes over the panel logic's 0.5 for the hold and springs back; nothing else moves.
TEST_P(PushJoystick, TakesTheAxisOverForTheHoldAndReturns) {
  const PushCase& c = GetParam();
  const std::string text =
      "0.2 right push joystick " + std::string(c.axis) + " " + c.sign + " for 1.0\n";
  const Played run = play(text, 3.4);
  report((std::string("push ") + c.axis + " " + c.sign).c_str(), run);
  std::printf("  held 1.3-2.3 s: [%.2f, %.2f], at 2.9 s %.3f, at 3.4 s %.3f\n",
              run.min(c.reading, 1.3, 2.3), run.max(c.reading, 1.3, 2.3), run.at(2.9).*c.reading,
              run.at(3.4).*c.reading);
  const double sign = std::string(c.sign) == "+" ? 1.0 : -1.0;
  EXPECT_GT(sign * run.min(c.reading, 1.3, 2.3), 0.0);
  EXPECT_GT(sign > 0 ? run.min(c.reading, 1.35, 2.3) : -run.max(c.reading, 1.35, 2.3), 0.9);
  EXPECT_LT(std::abs(run.at(3.4).*c.reading), 0.05);
  EXPECT_LT(std::max(run.max(c.reading, 2.9, 3.4), -run.min(c.reading, 2.9, 3.4)), 0.2);
  expect_untouched(run, {c.reading});
  EXPECT_LT(run.deepest, kMaxPenetration);
}

INSTANTIATE_TEST_SUITE_P(Axes, PushJoystick,
                         ::testing::Values(PushCase{"joy.x", "+", &R::joy_x},
                                           PushCase{"joy.x", "-", &R::joy_x},
                                           PushCase{"joy.y", "+", &R::joy_y},
                                           PushCase{"joy.y", "-", &R::joy_y}),
                         [](const ::testing::TestParamInfo<PushCase>& p) {
                           return std::string(p.param.axis).substr(4) +
                                  (std::string(p.param.sign) == "+" ? "_plus" : "_minus");
                         });

}  // namespace
