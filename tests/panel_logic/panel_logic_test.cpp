// panel_logic: Table 1 (manual), button edges and latches, attitude hold (13), automatic
// return (14), manual-over-automatic per axis, parameter validation, and the closed loop with
// the rigid body (body_dynamics) under a 10 ms zero-order-hold control step.
#include "panel_logic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

#include "body_dynamics.h"
#include "thrown.h"

namespace pl = lifeline::panel_logic;
namespace bd = lifeline::body_dynamics;

namespace {

using pl::Mode;
using pl::Vec3;

constexpr double kDeg = std::numbers::pi / 180.0;

// Distinct magnitudes per channel, so a command on the wrong axis cannot pass by accident.
pl::Parameters distinct_params() {
  pl::Parameters p;
  p.thrust = 10.0;
  p.torque_max = Vec3(1.5, 2.5, 3.5);
  return p;
}

// ---- Table 1 (and the sentence under it) written as data ------------------------------------
// The six output channels and the four joystick axes.
enum Channel : int { kFx, kFy, kFz, kTx, kTy, kTz };
enum Axis : int { kX, kY, kZ, kRot };

struct TableRow {
  Mode mode;
  Axis axis;
  Channel out;
  double at_minus;  // command at "-", in units of the channel's magnitude (F or T_i)
  double at_plus;   // command at "+"
};

// MODE = ROT: X- tau_Z = T_Z, X+ tau_Z = -T_Z; Z- tau_Y = T_Y, Z+ tau_Y = -T_Y.
// MODE = TRAN: X- F_X = -F, X+ F_X = F; Z- F_Z = -F, Z+ F_Z = F.
// Both modes: F_Y = F sgn(Y), tau_X = T_X sgn(Rot).
constexpr std::array<TableRow, 8> kTable1{{
    {Mode::rot, kX, kTz, +1, -1},
    {Mode::rot, kZ, kTy, +1, -1},
    {Mode::rot, kY, kFy, -1, +1},
    {Mode::rot, kRot, kTx, -1, +1},
    {Mode::tran, kX, kFx, -1, +1},
    {Mode::tran, kZ, kFz, -1, +1},
    {Mode::tran, kY, kFy, -1, +1},
    {Mode::tran, kRot, kTx, -1, +1},
}};

double magnitude(const pl::Parameters& p, Channel ch) {
  switch (ch) {
    case kFx:
    case kFy:
    case kFz:
      return p.thrust;
    case kTx:
      return p.torque_max.x();
    case kTy:
      return p.torque_max.y();
    case kTz:
      return p.torque_max.z();
  }
  return 0;
}

// The expected six commands for joystick signs s[axis] in {-1, 0, 1}, from the table only.
std::array<double, 6> expected_manual(const pl::Parameters& p, Mode mode,
                                      const std::array<int, 4>& s) {
  std::array<double, 6> out{};
  for (const TableRow& row : kTable1) {
    if (row.mode != mode) continue;
    const int sign = s[row.axis];
    if (sign < 0) out[row.out] = row.at_minus * magnitude(p, row.out);
    if (sign > 0) out[row.out] = row.at_plus * magnitude(p, row.out);
  }
  return out;
}

std::array<double, 6> channels(const pl::Commands& c) {
  return {c.force.x(), c.force.y(), c.force.z(), c.torque.x(), c.torque.y(), c.torque.z()};
}

int expected_thrusters(const std::array<double, 6>& ch) {
  int n = 0;
  for (int i = 0; i < 3; ++i) n += ch[i] != 0 ? 4 : 0;
  for (int i = 3; i < 6; ++i) n += ch[i] != 0 ? 2 : 0;
  return n;
}

pl::Inputs panel(bool power, Mode mode) {
  pl::Inputs u;
  u.pwr_switch = power ? 1.0 : 0.0;
  u.mode_switch = mode == Mode::tran ? 1.0 : 0.0;
  return u;
}

void set_joystick(pl::Inputs& u, const std::array<double, 4>& j) {
  u.joy_x = j[kX];
  u.joy_y = j[kY];
  u.joy_z = j[kZ];
  u.joy_rot = j[kRot];
}

// ---- Manual table -----------------------------------------------------------------------------

struct ManualCase {
  bool power;
  Mode mode;
};

class ManualTable : public ::testing::TestWithParam<ManualCase> {};

// Every joystick direction, alone and in all 3^4 = 81 combinations, against the table.
TEST_P(ManualTable, AllJoystickCombinations) {
  const auto [power, mode] = GetParam();
  const pl::Parameters p = distinct_params();
  const pl::State s;
  int cases = 0;
  for (int a = 0; a < 81; ++a) {
    const std::array<int, 4> sign{a % 3 - 1, (a / 3) % 3 - 1, (a / 9) % 3 - 1, (a / 27) % 3 - 1};
    pl::Inputs u = panel(power, mode);
    set_joystick(u, {1.0 * sign[0], 1.0 * sign[1], 1.0 * sign[2], 1.0 * sign[3]});
    const pl::Commands c = pl::commands(p, s, u);
    const std::array<double, 6> want =
        power ? expected_manual(p, mode, sign) : std::array<double, 6>{};
    SCOPED_TRACE("signs x y z rot = " + std::to_string(sign[0]) + " " + std::to_string(sign[1]) +
                 " " + std::to_string(sign[2]) + " " + std::to_string(sign[3]));
    const auto got = channels(c);
    for (int ch = 0; ch < 6; ++ch) EXPECT_EQ(got[ch], want[ch]) << "channel " << ch;
    EXPECT_EQ(c.powered, power);
    EXPECT_EQ(c.mode, mode);
    EXPECT_FALSE(c.aah_active);
    EXPECT_FALSE(c.rtrn_active);
    EXPECT_EQ(c.thrusters_on, expected_thrusters(want));
    ++cases;
  }
  EXPECT_EQ(cases, 81);
}

INSTANTIATE_TEST_SUITE_P(PowerAndMode, ManualTable,
                         ::testing::Values(ManualCase{true, Mode::rot},
                                           ManualCase{true, Mode::tran},
                                           ManualCase{false, Mode::rot},
                                           ManualCase{false, Mode::tran}),
                         [](const auto& param_info) {
                           return std::string(param_info.param.power ? "on_" : "off_") +
                                  (param_info.param.mode == Mode::rot ? "rot" : "tran");
                         });

TEST(ManualTable, SingleDeflectionsSpotChecks) {
  // The table read aloud, independent of the data table above.
  const pl::Parameters p = distinct_params();
  const pl::State s;
  pl::Inputs u = panel(true, Mode::rot);
  u.joy_x = -1;
  EXPECT_EQ(pl::commands(p, s, u).torque, Vec3(0, 0, 3.5));  // X- -> tau_Z = +T_Z
  u.joy_x = 1;
  EXPECT_EQ(pl::commands(p, s, u).torque, Vec3(0, 0, -3.5));  // X+ -> tau_Z = -T_Z
  u.joy_x = 0;
  u.joy_z = -1;
  EXPECT_EQ(pl::commands(p, s, u).torque, Vec3(0, 2.5, 0));  // Z- -> tau_Y = +T_Y
  u.joy_z = 1;
  EXPECT_EQ(pl::commands(p, s, u).torque, Vec3(0, -2.5, 0));  // Z+ -> tau_Y = -T_Y
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3::Zero());
  EXPECT_EQ(pl::commands(p, s, u).thrusters_on, 2);

  u = panel(true, Mode::tran);
  u.joy_x = 1;
  u.joy_z = -1;
  const pl::Commands c = pl::commands(p, s, u);
  EXPECT_EQ(c.force, Vec3(10, 0, -10));
  EXPECT_EQ(c.torque, Vec3::Zero());
  EXPECT_EQ(c.thrusters_on, 8);

  u.joy_y = -1;
  u.joy_rot = 1;
  const pl::Commands d = pl::commands(p, s, u);
  EXPECT_EQ(d.force, Vec3(10, -10, -10));
  EXPECT_EQ(d.torque, Vec3(1.5, 0, 0));
  EXPECT_EQ(d.thrusters_on, 14);
}

TEST(ManualTable, JoystickThresholds) {
  pl::Parameters p = distinct_params();
  p.joy_threshold = 0.3;
  const pl::State s;
  const double th = p.joy_threshold;
  const double tiny = 1e-9;
  for (const Mode mode : {Mode::rot, Mode::tran}) {
    for (int axis = 0; axis < 4; ++axis) {
      struct Probe {
        double deflection;
        int sign;
      };
      // Strictly beyond the threshold counts; the threshold itself is still neutral.
      for (const Probe probe :
           {Probe{th + tiny, 1}, Probe{th, 0}, Probe{th - tiny, 0}, Probe{-th + tiny, 0},
            Probe{-th, 0}, Probe{-th - tiny, -1}, Probe{0.0, 0}, Probe{1.0, 1}, Probe{-1.0, -1}}) {
        pl::Inputs u = panel(true, mode);
        std::array<double, 4> j{};
        j[axis] = probe.deflection;
        set_joystick(u, j);
        std::array<int, 4> sign{};
        sign[axis] = probe.sign;
        const auto want = expected_manual(p, mode, sign);
        const auto got = channels(pl::commands(p, s, u));
        for (int ch = 0; ch < 6; ++ch) {
          EXPECT_EQ(got[ch], want[ch]) << "mode " << static_cast<int>(mode) << " axis " << axis
                                       << " deflection " << probe.deflection << " channel " << ch;
        }
      }
    }
  }
}

TEST(ManualTable, SwitchThresholds) {
  const pl::Parameters p = distinct_params();
  const pl::State s;
  pl::Inputs u;
  u.joy_y = 1;
  u.pwr_switch = 0.5;  // "on above 0.5"
  EXPECT_FALSE(pl::commands(p, s, u).powered);
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3::Zero());
  u.pwr_switch = 0.5 + 1e-9;
  EXPECT_TRUE(pl::commands(p, s, u).powered);
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3(0, 10, 0));
  u.mode_switch = 0.5;
  EXPECT_EQ(pl::commands(p, s, u).mode, Mode::rot);
  u.mode_switch = 0.5 + 1e-9;
  EXPECT_EQ(pl::commands(p, s, u).mode, Mode::tran);
}

TEST(ManualTable, NonFiniteReadingsFireNothing) {
  const pl::Parameters p = distinct_params();
  pl::State s;
  s.aah_engaged = true;
  pl::Inputs u = panel(true, Mode::tran);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  set_joystick(u, {nan, nan, nan, nan});
  u.omega = Vec3(nan, nan, nan);
  const pl::Commands c = pl::commands(p, s, u);
  EXPECT_EQ(c.force, Vec3::Zero());
  EXPECT_EQ(c.torque, Vec3::Zero());
  EXPECT_EQ(c.thrusters_on, 0);
}

// ---- Buttons: edges, latches, power -----------------------------------------------------------

// Drives the controller like a master: commands at t, then commit.
struct Controller {
  pl::Parameters p = distinct_params();
  pl::State s;
  pl::Commands tick(const pl::Inputs& u) {
    const pl::Commands c = pl::commands(p, s, u);
    pl::commit(p, s, u);
    return c;
  }
};

pl::Inputs with_buttons(double aah, double rtrn, bool power = true) {
  pl::Inputs u = panel(power, Mode::rot);
  u.aah_button = aah;
  u.rtrn_button = rtrn;
  return u;
}

TEST(Buttons, HeldButtonTogglesOnceAndPressIsSeenAtOnce) {
  Controller k;
  EXPECT_FALSE(k.tick(with_buttons(0, 0)).aah_active);
  // Direct feedthrough: the press shows at the instant it happens, before any commit.
  EXPECT_TRUE(pl::commands(k.p, k.s, with_buttons(1, 0)).aah_active);
  for (int i = 0; i < 100; ++i) {
    EXPECT_TRUE(k.tick(with_buttons(1, 0)).aah_active) << "held, commit " << i;
  }
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(k.tick(with_buttons(0, 0)).aah_active);
  // Press again: off at that instant and while held.
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(k.tick(with_buttons(1, 0)).aah_active);
  EXPECT_FALSE(k.tick(with_buttons(0, 0)).aah_active);
  EXPECT_TRUE(k.tick(with_buttons(0.9, 0)).aah_active);  // a partial press above 0.5 counts
  EXPECT_TRUE(k.tick(with_buttons(0.4, 0)).aah_active);  // released below 0.5
  EXPECT_FALSE(k.tick(with_buttons(0.6, 0)).aah_active);
}

TEST(Buttons, ButtonAtExactlyHalfIsNotPressed) {
  Controller k;
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(k.tick(with_buttons(0.5, 0.5)).aah_active);
  EXPECT_FALSE(k.s.aah_engaged);
  EXPECT_FALSE(k.s.rtrn_engaged);
}

TEST(Buttons, CommandsIsPureAndCommitMatchesIt) {
  Controller k;
  const pl::State before = k.s;
  const pl::Inputs u = with_buttons(1, 1);
  const pl::Commands a = pl::commands(k.p, k.s, u);
  const pl::Commands b = pl::commands(k.p, k.s, u);
  EXPECT_EQ(a.aah_active, b.aah_active);
  EXPECT_EQ(a.rtrn_active, b.rtrn_active);
  EXPECT_EQ(k.s.aah_engaged, before.aah_engaged);
  pl::commit(k.p, k.s, u);
  EXPECT_EQ(k.s.aah_engaged || k.s.rtrn_engaged, a.aah_active);
  EXPECT_EQ(k.s.rtrn_engaged, a.rtrn_active);
  // After the commit, the same held inputs give the same commands (no second toggle).
  const pl::Commands c = pl::commands(k.p, k.s, u);
  EXPECT_EQ(c.aah_active, a.aah_active);
  EXPECT_EQ(c.rtrn_active, a.rtrn_active);
}

TEST(Buttons, ReturnEngagesAttitudeHoldAndLeavesItWhenDisengaged) {
  Controller k;
  k.tick(with_buttons(0, 0));
  pl::Commands c = k.tick(with_buttons(0, 1));
  EXPECT_TRUE(c.rtrn_active);
  EXPECT_TRUE(c.aah_active);  // return holds attitude
  k.tick(with_buttons(0, 0));
  c = k.tick(with_buttons(0, 1));  // second RTRN press: return off, attitude hold stays
  EXPECT_FALSE(c.rtrn_active);
  EXPECT_TRUE(c.aah_active);
  k.tick(with_buttons(0, 0));
  c = k.tick(with_buttons(1, 0));  // AAH press: attitude hold off
  EXPECT_FALSE(c.aah_active);
  EXPECT_FALSE(c.rtrn_active);
}

TEST(Buttons, DisengagingAttitudeHoldEndsReturn) {
  Controller k;
  k.tick(with_buttons(0, 0));
  EXPECT_TRUE(k.tick(with_buttons(0, 1)).rtrn_active);
  k.tick(with_buttons(0, 0));
  const pl::Commands c = k.tick(with_buttons(1, 0));  // return needs attitude hold
  EXPECT_FALSE(c.aah_active);
  EXPECT_FALSE(c.rtrn_active);
  EXPECT_FALSE(k.s.aah_engaged);
  EXPECT_FALSE(k.s.rtrn_engaged);
}

TEST(Buttons, ReturnOnTopOfAttitudeHold) {
  Controller k;
  k.tick(with_buttons(1, 0));
  k.tick(with_buttons(0, 0));
  pl::Commands c = k.tick(with_buttons(0, 1));
  EXPECT_TRUE(c.aah_active);
  EXPECT_TRUE(c.rtrn_active);
  k.tick(with_buttons(0, 0));
  c = k.tick(with_buttons(1, 0));
  EXPECT_FALSE(c.aah_active);
  EXPECT_FALSE(c.rtrn_active);
}

TEST(Buttons, SimultaneousPresses) {
  Controller k;
  k.tick(with_buttons(0, 0));
  pl::Commands c = k.tick(with_buttons(1, 1));  // off -> both toggled on
  EXPECT_TRUE(c.aah_active);
  EXPECT_TRUE(c.rtrn_active);
  k.tick(with_buttons(0, 0));
  c = k.tick(with_buttons(1, 1));  // both on -> both toggled off
  EXPECT_FALSE(c.aah_active);
  EXPECT_FALSE(c.rtrn_active);
  k.tick(with_buttons(1, 0));  // attitude hold only
  k.tick(with_buttons(0, 0));
  c = k.tick(with_buttons(1, 1));  // engaging return wins over dropping attitude hold
  EXPECT_TRUE(c.aah_active);
  EXPECT_TRUE(c.rtrn_active);
}

TEST(Buttons, PressesWhileUnpoweredAreIgnored) {
  Controller k;
  for (int i = 0; i < 3; ++i) {
    const pl::Commands c = k.tick(with_buttons(1, 1, /*power=*/false));
    EXPECT_FALSE(c.powered);
    EXPECT_FALSE(c.aah_active);
    EXPECT_FALSE(c.rtrn_active);
    k.tick(with_buttons(0, 0, false));
  }
  pl::Commands c = k.tick(with_buttons(0, 0, true));
  EXPECT_TRUE(c.powered);
  EXPECT_FALSE(c.aah_active);
  EXPECT_FALSE(c.rtrn_active);
  // A button already held when power comes on is not a press; release and press is.
  k.tick(with_buttons(1, 0, false));
  EXPECT_FALSE(k.tick(with_buttons(1, 0, true)).aah_active);
  EXPECT_FALSE(k.tick(with_buttons(0, 0, true)).aah_active);
  EXPECT_TRUE(k.tick(with_buttons(1, 0, true)).aah_active);
}

TEST(Buttons, PowerOffDisengagesAndSilences) {
  Controller k;
  k.tick(with_buttons(0, 1));
  k.tick(with_buttons(0, 0));
  ASSERT_TRUE(k.s.rtrn_engaged);
  ASSERT_TRUE(k.s.aah_engaged);
  // Unpowered with a large tumble, a deflected joystick and far from the target: nothing.
  pl::Inputs off = with_buttons(0, 0, false);
  off.omega = Vec3(0.3, -0.3, 0.3);
  off.r = Vec3(50, 0, 0);
  off.joy_x = 1;
  off.joy_y = -1;
  const pl::Commands c = k.tick(off);
  EXPECT_FALSE(c.powered);
  EXPECT_FALSE(c.aah_active);
  EXPECT_FALSE(c.rtrn_active);
  EXPECT_EQ(c.force, Vec3::Zero());
  EXPECT_EQ(c.torque, Vec3::Zero());
  EXPECT_EQ(c.thrusters_on, 0);
  EXPECT_FALSE(k.s.aah_engaged);
  EXPECT_FALSE(k.s.rtrn_engaged);
  // Power back on: the latches stay cleared.
  pl::Inputs on = off;
  on.pwr_switch = 1;
  on.joy_x = on.joy_y = 0;
  const pl::Commands d = k.tick(on);
  EXPECT_TRUE(d.powered);
  EXPECT_FALSE(d.aah_active);
  EXPECT_FALSE(d.rtrn_active);
  EXPECT_EQ(d.thrusters_on, 0);
}

// ---- Attitude hold (13) ---------------------------------------------------------------------

pl::State engaged(bool aah, bool rtrn) {
  pl::State s;
  s.aah_engaged = aah;
  s.rtrn_engaged = rtrn;
  return s;
}

TEST(AttitudeHold, RelayWithDeadZoneOnEachAxis) {
  const pl::Parameters p = distinct_params();
  const pl::State s = engaged(true, false);
  const double eps = p.aah_deadband;
  for (int i = 0; i < 3; ++i) {
    struct Probe {
      double omega;
      int sign;
    };
    // tau_i = -T_i for omega_i > eps, 0 for |omega_i| <= eps, +T_i for omega_i < -eps.
    for (const Probe probe : {Probe{eps * 1.001, -1}, Probe{eps, 0}, Probe{0, 0}, Probe{-eps, 0},
                              Probe{-eps * 1.001, 1}, Probe{1.0, -1}, Probe{-1.0, 1}}) {
      pl::Inputs u = panel(true, Mode::rot);
      u.omega[i] = probe.omega;
      const pl::Commands c = pl::commands(p, s, u);
      Vec3 want = Vec3::Zero();
      want[i] = probe.sign * p.torque_max[i];
      EXPECT_EQ(c.torque, want) << "axis " << i << " omega " << probe.omega;
      EXPECT_EQ(c.force, Vec3::Zero());
      EXPECT_TRUE(c.aah_active);
      EXPECT_FALSE(c.rtrn_active);
      EXPECT_EQ(c.thrusters_on, probe.sign != 0 ? 2 : 0);
    }
  }
  pl::Inputs u = panel(true, Mode::tran);
  u.omega = Vec3(0.1, -0.1, 0.1);
  const pl::Commands c = pl::commands(p, s, u);
  EXPECT_EQ(c.torque, Vec3(-1.5, 2.5, -3.5));
  EXPECT_EQ(c.thrusters_on, 6);
}

// ---- Automatic return (14) --------------------------------------------------------------------

TEST(Return, ConvergingSignOutsideTheRadius) {
  // (14) as printed would fire away from the target; the converging law fires toward it.
  const pl::Parameters p = distinct_params();  // r_d = 0, v_r = 0.2, l = 1, chi = 0.02
  const pl::State s = engaged(true, true);
  pl::Inputs u = panel(true, Mode::rot);
  u.r = Vec3(5, 0, 0);
  pl::Commands c = pl::commands(p, s, u);
  EXPECT_EQ(c.force, Vec3(-10, 0, 0));  // v_d = (-0.2, 0, 0), at rest: accelerate toward r_d
  EXPECT_TRUE(c.rtrn_active);
  EXPECT_TRUE(c.aah_active);
  EXPECT_EQ(c.thrusters_on, 4);
  u.v = Vec3(-0.2 + 0.019, 0.019, -0.019);  // within chi on every axis: coast
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3::Zero());
  u.v = Vec3(-0.25, 0.03, -0.03);  // too fast toward it, drifting in y and z: correct all
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3(10, -10, 10));
  // v_d has magnitude v_r whatever the distance outside l.
  u.r = Vec3(0, 0, -300);
  u.v = Vec3(0, 0, 0.2);
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3::Zero());
}

TEST(Return, RampInsideTheRadius) {
  const pl::Parameters p = distinct_params();
  const pl::State s = engaged(true, true);
  pl::Inputs u = panel(true, Mode::rot);
  u.r = Vec3(0.5, 0, 0);  // inside l = 1: v_d = v_r (r_d - r) / l = (-0.1, 0, 0)
  u.v = Vec3(-0.09, 0, 0);
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3::Zero());
  // With the paper's v_d = 0 this drift toward the target would be braked (+F); with the
  // ramp it is slower than wanted and is pushed on (-F).
  u.v = Vec3(-0.05, 0, 0);
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3(-10, 0, 0));
  // Continuous at l: just inside and just outside give the same v_d.
  u.v = Vec3(-0.2 + 0.0199, 0, 0);
  u.r = Vec3(1.0 - 1e-9, 0, 0);
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3::Zero());
  u.r = Vec3(1.0 + 1e-9, 0, 0);
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3::Zero());
  // At the target, at rest: nothing to do.
  u.r = p.rtrn_target;
  u.v = Vec3::Zero();
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3::Zero());
  EXPECT_EQ(pl::commands(p, s, u).thrusters_on, 0);
}

TEST(Return, ErrorIsTakenInTheBodyFrame) {
  pl::Parameters p = distinct_params();
  p.rtrn_target = Vec3(3, -2, 7);
  const pl::State s = engaged(true, true);
  pl::Inputs u = panel(true, Mode::rot);
  u.r = p.rtrn_target;     // v_d = 0
  u.v = Vec3(-0.1, 0, 0);  // e_v = (0.1, 0, 0) in WCS
  // LCS x is WCS y after 90 degrees about z, so WCS x is LCS -y.
  u.q = pl::Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3(0, -10, 0));
  // A non-unit sensor quaternion is normalised, not used as a scaling.
  u.q.coeffs() *= 3.0;
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3(0, -10, 0));
  // About x by 90 degrees: LCS y -> WCS z and LCS z -> WCS -y.
  u.q = pl::Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX()));
  u.v = Vec3(0, 0.1, -0.1);  // e_v = (0, -0.1, 0.1) WCS = (0, 0.1, 0.1) LCS
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3(0, 10, 10));
}

// ---- Manual wins on its own axis ------------------------------------------------------------

TEST(ManualWins, RotModeJoystickOverAttitudeHold) {
  const pl::Parameters p = distinct_params();
  const pl::State s = engaged(true, false);
  pl::Inputs u = panel(true, Mode::rot);
  // Attitude hold alone would give tau = (-T_X, +T_Y, +T_Z).
  u.omega = Vec3(0.1, -0.1, -0.1);
  EXPECT_EQ(pl::commands(p, s, u).torque, Vec3(-1.5, 2.5, 3.5));
  u.joy_x = 1;  // X+ -> tau_Z = -T_Z, manual; tau_X and tau_Y still automatic
  pl::Commands c = pl::commands(p, s, u);
  EXPECT_EQ(c.torque, Vec3(-1.5, 2.5, -3.5));
  EXPECT_TRUE(c.aah_active);
  u.joy_x = 0;
  u.joy_z = 1;  // Z+ -> tau_Y = -T_Y, manual
  EXPECT_EQ(pl::commands(p, s, u).torque, Vec3(-1.5, -2.5, 3.5));
  u.joy_z = 0;
  u.joy_rot = 1;  // Rot+ -> tau_X = +T_X, manual
  EXPECT_EQ(pl::commands(p, s, u).torque, Vec3(1.5, 2.5, 3.5));
  u.joy_rot = 0;
  u.joy_y = -1;  // Y is a force axis: all three torques stay automatic
  c = pl::commands(p, s, u);
  EXPECT_EQ(c.torque, Vec3(-1.5, 2.5, 3.5));
  EXPECT_EQ(c.force, Vec3(0, -10, 0));
  EXPECT_EQ(c.thrusters_on, 4 + 6);
  // Inside the dead zone the manual command still fires, the others coast.
  u.joy_y = 0;
  u.joy_x = -1;
  u.omega = Vec3::Zero();
  EXPECT_EQ(pl::commands(p, s, u).torque, Vec3(0, 0, 3.5));
}

TEST(ManualWins, TranModeJoystickOverReturn) {
  const pl::Parameters p = distinct_params();
  const pl::State s = engaged(true, true);
  pl::Inputs u = panel(true, Mode::tran);
  u.r = p.rtrn_target;  // v_d = 0, so e_v = -v
  u.v = Vec3(0.1, -0.1, 0.1);
  u.omega = Vec3(0.1, 0.1, -0.1);
  pl::Commands c = pl::commands(p, s, u);
  EXPECT_EQ(c.force, Vec3(-10, 10, -10));
  EXPECT_EQ(c.torque, Vec3(-1.5, -2.5, 3.5));
  u.joy_x = 1;  // X+ -> F_X = +F, manual; return still acts on F_Y, F_Z
  c = pl::commands(p, s, u);
  EXPECT_EQ(c.force, Vec3(10, 10, -10));
  EXPECT_EQ(c.torque, Vec3(-1.5, -2.5, 3.5));  // TRAN's X claims no torque axis
  EXPECT_TRUE(c.rtrn_active);
  EXPECT_TRUE(c.aah_active);
  EXPECT_EQ(c.thrusters_on, 12 + 6);
  u.joy_x = 0;
  u.joy_y = -1;  // Y- -> F_Y = -F
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3(-10, -10, -10));
  u.joy_y = 0;
  u.joy_z = 1;  // Z+ -> F_Z = +F
  EXPECT_EQ(pl::commands(p, s, u).force, Vec3(-10, 10, 10));
  u.joy_z = 0;
  u.joy_rot = 1;  // Rot+ -> tau_X = +T_X over attitude hold
  c = pl::commands(p, s, u);
  EXPECT_EQ(c.force, Vec3(-10, 10, -10));
  EXPECT_EQ(c.torque, Vec3(1.5, -2.5, 3.5));
}

TEST(ManualWins, RotModeDuringReturn) {
  const pl::Parameters p = distinct_params();
  const pl::State s = engaged(true, true);
  pl::Inputs u = panel(true, Mode::rot);
  u.r = p.rtrn_target;            // v_d = 0, so e_v = -v
  u.v = Vec3(0.1, 0.1, 0.1);      // return alone: F = (-F, -F, -F)
  u.omega = Vec3(0.1, 0.1, 0.1);  // attitude hold alone: tau = (-T_X, -T_Y, -T_Z)
  u.joy_x = -1;                   // ROT X- -> tau_Z = +T_Z; ROT's X claims no force axis
  u.joy_y = 1;                    // Y+ -> F_Y = +F
  const pl::Commands c = pl::commands(p, s, u);
  EXPECT_EQ(c.force, Vec3(-10, 10, -10));
  EXPECT_EQ(c.torque, Vec3(-1.5, -2.5, 3.5));
  EXPECT_EQ(c.thrusters_on, 12 + 6);
}

// ---- validate() -------------------------------------------------------------------------------

std::string validate_message(const pl::Parameters& p) {
  return lifeline::testing::message_of<std::invalid_argument>([&] { pl::validate(p); }, "valid");
}

TEST(Validate, DefaultsAreValid) {
  EXPECT_EQ(validate_message(pl::Parameters{}), "valid");
}

TEST(Validate, MessagesNameTheIcdParameter) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    void (*edit)(pl::Parameters&, double);
    double value;
    const char* message;
  };
  const Case cases[] = {
      {[](pl::Parameters& p, double x) { p.thrust = x; }, 0, "thrust must be positive, got 0"},
      {[](pl::Parameters& p, double x) { p.thrust = x; }, -1, "thrust must be positive, got -1"},
      {[](pl::Parameters& p, double x) { p.thrust = x; }, inf, "thrust must be finite, got inf"},
      {[](pl::Parameters& p, double x) { p.torque_max.x() = x; }, -2,
       "torque_max.x must be positive, got -2"},
      {[](pl::Parameters& p, double x) { p.torque_max.y() = x; }, 0,
       "torque_max.y must be positive, got 0"},
      {[](pl::Parameters& p, double x) { p.torque_max.z() = x; }, nan,
       "torque_max.z must be finite, got nan"},
      {[](pl::Parameters& p, double x) { p.aah_deadband = x; }, 0,
       "aah.deadband must be positive, got 0"},
      {[](pl::Parameters& p, double x) { p.aah_deadband = x; }, -0.5,
       "aah.deadband must be positive, got -0.5"},
      {[](pl::Parameters& p, double x) { p.rtrn_target.x() = x; }, nan,
       "rtrn.target.x must be finite, got nan"},
      {[](pl::Parameters& p, double x) { p.rtrn_target.y() = x; }, -inf,
       "rtrn.target.y must be finite, got -inf"},
      {[](pl::Parameters& p, double x) { p.rtrn_target.z() = x; }, inf,
       "rtrn.target.z must be finite, got inf"},
      {[](pl::Parameters& p, double x) { p.rtrn_speed = x; }, 0,
       "rtrn.speed must be positive, got 0"},
      {[](pl::Parameters& p, double x) { p.rtrn_radius = x; }, -1,
       "rtrn.radius must be positive, got -1"},
      {[](pl::Parameters& p, double x) { p.rtrn_tolerance = x; }, 0,
       "rtrn.tolerance must be positive, got 0"},
      {[](pl::Parameters& p, double x) { p.joy_threshold = x; }, 0,
       "joy.threshold must be in (0, 1), got 0"},
      {[](pl::Parameters& p, double x) { p.joy_threshold = x; }, 1,
       "joy.threshold must be in (0, 1), got 1"},
      {[](pl::Parameters& p, double x) { p.joy_threshold = x; }, nan,
       "joy.threshold must be in (0, 1), got nan"},
  };
  for (const Case& c : cases) {
    pl::Parameters p;
    c.edit(p, c.value);
    EXPECT_EQ(validate_message(p), c.message);
  }
  pl::Parameters ok;
  ok.rtrn_target = Vec3(-100, 0, 1e3);  // any finite target
  ok.joy_threshold = 0.05;
  EXPECT_EQ(validate_message(ok), "valid");
}

// ---- Closed loop with the rigid body ----------------------------------------------------------
// The master's scheme: at each 10 ms tick the commands are computed from the sensors at t and
// held (zero-order hold) while the body is stepped t -> t + h with RK4 at 1 ms.

constexpr double kControlStep = 0.01;  // s

struct Loop {
  bd::Parameters body;
  pl::Parameters ctrl;
  bd::State x;
  pl::State s;
  double t = 0;

  pl::Inputs sense(const pl::Inputs& panel_readings) const {
    pl::Inputs u = panel_readings;
    u.r = x.r;
    u.v = x.v;
    u.q = x.q;
    u.omega = x.omega;
    return u;
  }
  // One control period with the given panel readings; returns the commands that were held.
  pl::Commands tick(const pl::Inputs& panel_readings) {
    const pl::Inputs u = sense(panel_readings);
    const pl::Commands c = pl::commands(ctrl, s, u);
    pl::commit(ctrl, s, u);
    bd::Inputs thrust;
    thrust.force = c.force;
    thrust.torque = c.torque;
    bd::step(body, x, thrust, kControlStep);
    t += kControlStep;
    return c;
  }
};

Loop make_loop(const bd::Parameters& body) {
  Loop k;
  k.body = body;
  k.body.integrator = bd::Integrator::rk4;
  k.body.max_step = 1e-3;
  k.x = bd::initial_state(k.body);
  return k;
}

double max_abs(const Vec3& v) {
  return v.cwiseAbs().maxCoeff();
}

class AttitudeHoldLoop : public ::testing::TestWithParam<Vec3> {};

TEST_P(AttitudeHoldLoop, ArrestsATumbleAndStaysInTheDeadZone) {
  bd::Parameters body;  // m = 270 kg, I = (80, 90, 25) kg m^2
  body.omega0 = GetParam();
  body.q0 = bd::Quat(Eigen::AngleAxisd(0.3, Vec3(1, -1, 2).normalized()));
  Loop k = make_loop(body);
  const double eps = k.ctrl.aah_deadband;
  const Vec3 I = k.body.inertia;
  const Vec3 T = k.ctrl.torque_max;

  pl::Inputs press = panel(true, Mode::rot);
  press.aah_button = 1;
  const pl::Inputs idle = panel(true, Mode::rot);

  const double duration = 120.0;
  double t_arrest = -1;
  double worst_after = 0;  // max_i |omega_i| after arrest
  int firing_after = 0;    // control ticks with any torque after arrest
  bool always_active = true;
  while (k.t < duration - 1e-9) {
    const bool held = k.t < 0.2;  // a 0.2 s press
    if (t_arrest < 0 && max_abs(k.x.omega) <= eps) t_arrest = k.t;
    if (t_arrest >= 0) worst_after = std::max(worst_after, max_abs(k.x.omega));
    const pl::Commands c = k.tick(held ? press : idle);
    always_active = always_active && c.aah_active && !c.rtrn_active;
    if (t_arrest >= 0 && c.thrusters_on > 0) ++firing_after;
    EXPECT_EQ(c.force, Vec3::Zero());
  }
  worst_after = std::max(worst_after, max_abs(k.x.omega));

  ASSERT_GE(t_arrest, 0) << "never arrested; omega = " << k.x.omega.transpose();
  EXPECT_TRUE(always_active);
  // The relay sees omega only at the 10 ms ticks, so inside the dead zone the gyroscopic
  // terms of (9), |I_j - I_k| |omega_j omega_k| / I_i with |omega| <~ eps, can carry a rate
  // past eps by at most one tick's worth before the relay pushes it back. That is the only
  // excursion allowed (a factor 2 for rates themselves just past eps).
  const double coupling =
      std::max({std::abs(I.y() - I.z()) / I.x(), std::abs(I.z() - I.x()) / I.y(),
                std::abs(I.x() - I.y()) / I.z()});
  const double one_tick = 2.0 * coupling * eps * eps * kControlStep;
  EXPECT_LE(worst_after, eps + one_tick) << "left the dead zone after arrest";

  // Torque authority. Each axis alone needs I_i |omega_i0| / T_i at full torque; the
  // gyroscopic coupling of (9) (bounded by (12)) moves momentum between axes, hence a margin.
  // The inertial angular momentum can shrink no faster than |tau| <= |T|, which bounds the time
  // from below whatever the coupling.
  const Vec3 omega0 = GetParam();
  const double per_axis = (I.cwiseProduct(omega0).cwiseAbs().cwiseQuotient(T)).maxCoeff();
  const double h0 = I.cwiseProduct(omega0).norm();
  const double h_inside = (I * eps).norm();
  const double lower = (h0 - h_inside) / T.norm();
  const double upper = 1.5 * per_axis + 1.0;
  std::printf(
      "[ closed loop ] attitude hold from omega0 = (%.1f, %.1f, %.1f) deg/s: arrest at "
      "%.2f s (bounds %.2f .. %.2f s, per-axis %.2f s), max |omega_i| after %.7f rad/s "
      "(eps %.7f + one tick %.1e), %d firing ticks after\n",
      omega0.x() / kDeg, omega0.y() / kDeg, omega0.z() / kDeg, t_arrest, lower, upper, per_axis,
      worst_after, eps, one_tick, firing_after);
  EXPECT_GE(t_arrest, lower);
  EXPECT_LE(t_arrest, upper);
}

INSTANTIATE_TEST_SUITE_P(TwoAxisTumbles, AttitudeHoldLoop,
                         ::testing::Values(Vec3(10 * kDeg, 0, 10 * kDeg),
                                           Vec3(10 * kDeg, -10 * kDeg, 0),
                                           Vec3(0, 10 * kDeg, -10 * kDeg)));

struct ReturnCase {
  const char* name;
  double orbit_n;
};

void PrintTo(const ReturnCase& c, std::ostream* os) {
  *os << c.name;
}

class ReturnLoop : public ::testing::TestWithParam<ReturnCase> {};

TEST_P(ReturnLoop, ReachesTheTargetAndStaysWithinTheRadius) {
  bd::Parameters body;
  body.r0 = Vec3(10, -4, 3);
  body.v0 = Vec3(0.3, 0, 0);
  body.q0 = bd::Quat(Eigen::AngleAxisd(40 * kDeg, Vec3(1, 2, 3).normalized()));
  body.omega0 = Vec3(2 * kDeg, -3 * kDeg, 1.5 * kDeg);  // a residual tumble
  body.orbit_n = GetParam().orbit_n;
  Loop k = make_loop(body);
  const pl::Parameters& p = k.ctrl;  // r_d = 0, v_r = 0.2 m/s, l = 1 m, chi = 0.02 m/s
  const double l = p.rtrn_radius;

  pl::Inputs press = panel(true, Mode::rot);
  press.rtrn_button = 1;
  const pl::Inputs idle = panel(true, Mode::rot);

  const double duration = 300.0;
  const double d0 = (body.r0 - p.rtrn_target).norm();
  double t_arrive = -1;
  double worst_after = 0;  // max distance after arrival
  double t_attitude = -1;  // first time every |omega_i| <= eps
  double worst_late = 0;   // max distance over the last 100 s
  bool always_active = true;
  while (k.t < duration - 1e-9) {
    const double dist = (k.x.r - p.rtrn_target).norm();
    if (t_arrive < 0 && dist <= l) t_arrive = k.t;
    if (t_arrive >= 0) worst_after = std::max(worst_after, dist);
    if (k.t >= duration - 100.0) worst_late = std::max(worst_late, dist);
    if (t_attitude < 0 && max_abs(k.x.omega) <= p.aah_deadband) t_attitude = k.t;
    const pl::Commands c = k.tick(k.t < 0.2 ? press : idle);
    always_active = always_active && c.rtrn_active && c.aah_active;
  }
  const double final_dist = (k.x.r - p.rtrn_target).norm();
  worst_after = std::max(worst_after, final_dist);

  ASSERT_GE(t_arrive, 0) << "never within l; r = " << k.x.r.transpose();
  EXPECT_TRUE(always_active);
  EXPECT_LE(worst_after, l);
  // The ramp inside l keeps pulling inward: the body settles well inside, not at the rim.
  EXPECT_LE(worst_late, 0.5 * l);
  EXPECT_LE(max_abs(k.x.omega), p.aah_deadband) << "attitude hold lost the tumble";
  EXPECT_GE(t_attitude, 0);

  // Timing: once the velocity error is inside chi on every axis the approach speed is at
  // most v_r + sqrt(3) chi, which bounds the time from below. From above: reversing v0 into
  // v_d at the weakest single-axis acceleration F/m, then the rest at v_r - sqrt(3) chi.
  const double a = p.thrust / body.mass;
  const Vec3 vd0 = p.rtrn_speed * (p.rtrn_target - body.r0).normalized();
  const double t_turn = (body.v0 - vd0).norm() / a;
  const double drift = body.v0.norm() * t_turn;
  const double lower = (d0 - l) / (p.rtrn_speed + std::sqrt(3.0) * p.rtrn_tolerance);
  const double upper =
      t_turn + (d0 - l + drift) / (p.rtrn_speed - std::sqrt(3.0) * p.rtrn_tolerance);
  std::printf(
      "[ closed loop ] return (%s) from %.2f m: within l = %.1f m at %.2f s (bounds "
      "%.2f .. %.2f s), max distance after %.3f m, over the last 100 s %.3f m, final %.3f m, "
      "|v| %.4f m/s, attitude in dead zone at %.2f s\n",
      GetParam().name, d0, l, t_arrive, lower, upper, worst_after, worst_late, final_dist,
      k.x.v.norm(), t_attitude);
  EXPECT_GE(t_arrive, lower);
  EXPECT_LE(t_arrive, upper);
}

INSTANTIATE_TEST_SUITE_P(FreeSpaceAndOrbit, ReturnLoop,
                         ::testing::Values(ReturnCase{"free_space", 0.0},
                                           ReturnCase{"iss_orbit", 0.00113}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
