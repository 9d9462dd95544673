// The two hands and the panel stepped together (scene.h): tracking at 1 m/s within 1 cm and
// 2 degrees at a 1 ms step with the implicit PD; a fingertip pressing the RTRN cap past half
// travel with less than 1 mm of penetration, the cap springing back when released; a toggle
// flipped by a finger staying flipped; the joystick turned by a finger returning to neutral.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "allocation_counter.h"
#include "collision.h"
#include "scene.h"

namespace hd = lifeline::hand_dynamics;
using hd::JointVector;
using hd::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kRight = 1;
const int kIndexTip = hd::finger_body(1, 2);

class Scene : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int h = 0; h < 2; ++h) {
      data_.q_desired[h] = away(h);
      data_.qd_desired[h].setZero();
    }
    hd::reset(model_, data_);
  }

  // A hand well clear of the panel.
  static JointVector away(int hand) {
    JointVector q = JointVector::Zero();
    q << 0.15, hand == 0 ? -0.25 : 0.25, -0.05, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
        0;
    return q;
  }

  // The right hand pointing down (+z, psi = -90 deg) with the index straight and the other
  // fingers curled into a fist, its index fingertip at `tip` (CCS).
  JointVector pointing_at(const Vec3& tip) const {
    JointVector q = JointVector::Zero();
    q[5] = -kPi / 2;
    for (int f : {0, 2, 3, 4}) {
      q[hd::finger_body(f, 0)] = 1.3;
      q[hd::finger_body(f, 1)] = 1.5;
      q[hd::finger_body(f, 2)] = 1.1;
    }
    hd::HandData d;
    d.q = q;
    hd::forward_kinematics(model_.hands[kRight], d);
    const Vec3 at_origin = hd::body_point(d, kIndexTip, fingertip_in_body());
    q.head<3>() = tip - at_origin;
    return q;
  }

  Vec3 fingertip_in_body() const {
    return Vec3(hd::eva_glove_hand().fingers[1].phalanges[2].length, 0, 0);
  }
  Vec3 fingertip() const {
    return hd::body_point(data_.hands[kRight], kIndexTip, fingertip_in_body());
  }

  // Moves the right hand's target linearly to q over `seconds`, stepping all the while;
  // returns the deepest penetration seen.
  double move_to(const JointVector& q, double seconds) {
    const JointVector from = data_.q_desired[kRight];
    const int n = static_cast<int>(std::lround(seconds / model_.settings.dt));
    double deepest = 0;
    for (int k = 1; k <= n; ++k) {
      const double s = static_cast<double>(k) / n;
      data_.q_desired[kRight] = from + s * (q - from);
      data_.qd_desired[kRight] = (q - from) / seconds;
      hd::step(model_, data_);
      deepest = std::max(deepest, data_.max_penetration);
    }
    data_.qd_desired[kRight].setZero();
    return deepest;
  }

  void hold(double seconds) { move_to(data_.q_desired[kRight], seconds); }

  hd::PanelReadings readings() const { return hd::panel_readings(model_.panel, data_.panel_q); }

  hd::SceneModel model_;
  hd::SceneData data_;
};

// Free motion at 1 m/s (a sweep of +-0.1 m at 10 rad/s) with the wrist turning at up to
// 3 rad/s and the fingers opening and closing: the hand stays within 1 cm and 2 degrees of
// its target at dt = 1 ms, and nothing blows up.
TEST_F(Scene, TracksWithin1cmAnd2DegreesAt1MetrePerSecond) {
  const JointVector base = away(kRight);
  double worst_position = 0, worst_angle = 0;
  for (int k = 1; k <= 3000; ++k) {
    const double t = k * model_.settings.dt;
    JointVector q = base, qd = JointVector::Zero();
    q[0] += 0.1 * std::sin(10 * t);
    qd[0] = 1.0 * std::cos(10 * t);
    q[3] += 0.5 * std::sin(6 * t);
    qd[3] = 3.0 * std::cos(6 * t);
    for (int i = hd::kBaseDof; i < hd::kDof; ++i) {  // within the joint's range
      const hd::Body& b = model_.hands[kRight].body(i);
      const double mid = 0.5 * (b.lower_limit + b.upper_limit);
      const double amplitude = 0.3 * (b.upper_limit - b.lower_limit);
      q[i] = mid + amplitude * std::sin(4 * t);
      qd[i] = 4 * amplitude * std::cos(4 * t);
    }
    data_.q_desired[kRight] = q;
    data_.qd_desired[kRight] = qd;
    hd::step(model_, data_);
    if (t < 0.3) continue;  // the start from rest
    const JointVector e = data_.hands[kRight].q - q;
    worst_position = std::max(worst_position, e.head<3>().norm());
    worst_angle = std::max(worst_angle, e.tail<hd::kDof - 3>().cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(data_.contacts, 0);
  EXPECT_LT(worst_position, 0.01);
  EXPECT_LT(worst_angle, 2.0 * kPi / 180);
  std::printf("tracking: worst %.2f mm, %.3f deg\n", 1e3 * worst_position, worst_angle * 180 / kPi);
  EXPECT_TRUE(data_.hands[kRight].q.allFinite());
}

// The index fingertip pressed onto the RTRN cap, its target 1 cm inside: the cap goes past
// half travel (its reading crosses 0.5) with the finger less than 1 mm inside it; released,
// the cap springs back out.
TEST_F(Scene, AFingertipPressesTheRtrnButtonWithoutSinkingIntoIt) {
  const hd::PanelParameters& p = model_.panel;
  const Vec3 cap_top = p.rtrn_rest - Vec3(0, 0, p.rtrn_half.z());
  const double radius = hd::eva_glove_hand().fingers[1].phalanges[2].radius;
  const Vec3 above = cap_top - Vec3(0, 0, radius + 0.02);
  move_to(pointing_at(above), 0.5);
  hold(0.2);
  EXPECT_EQ(data_.contacts, 0);
  EXPECT_NEAR((fingertip() - above).norm(), 0.0, 0.002);
  const double deepest = move_to(pointing_at(cap_top + Vec3(0, 0, 0.01 - radius)), 0.5);
  hold(0.3);
  EXPECT_GT(readings().rtrn_button, 0.5);
  EXPECT_GT(data_.contacts, 0);
  EXPECT_LT(deepest, 0.001);
  std::printf("press: reading %.3f, deepest %.3f mm, %d contacts, %d sweeps, residual %.2e\n",
              readings().rtrn_button, 1e3 * deepest, data_.contacts, data_.iterations,
              data_.residual);
  EXPECT_LT(data_.residual, 1e-6);
  move_to(pointing_at(above), 0.3);
  hold(0.3);
  EXPECT_LT(readings().rtrn_button, 0.05);
}

// A finger sweeps the PWR lever over from off to on and leaves: the detent holds it on.
TEST_F(Scene, AToggleFlippedByAFingerStaysFlipped) {
  const hd::PanelParameters& p = model_.panel;
  ASSERT_LT(readings().pwr_switch, 0.05);
  const double radius = hd::eva_glove_hand().fingers[1].phalanges[2].radius;
  // The lever's tip, leaning toward the trainee (-x) when off; the fingertip comes from
  // behind it, at 80 % of its height, and pushes it forward.
  const Vec3 level = p.pwr_pivot - Vec3(0, 0, 0.8 * p.lever_length * std::cos(0.35));
  move_to(pointing_at(level - Vec3(0.03 + radius, 0, 0.03)), 0.4);
  move_to(pointing_at(level - Vec3(0.03 + radius, 0, 0)), 0.3);
  move_to(pointing_at(level + Vec3(0.02, 0, 0)), 0.6);
  move_to(pointing_at(level + Vec3(0.02, 0, -0.04)), 0.4);
  hold(0.5);
  EXPECT_GT(readings().pwr_switch, 0.95);
  EXPECT_EQ(data_.contacts, 0);
}

// A finger pushes the grip's tip toward +y (joy.y), then leaves: the spring brings it back.
TEST_F(Scene, TheJoystickReturnsToNeutralWhenReleased) {
  const hd::PanelParameters& p = model_.panel;
  const double radius = hd::eva_glove_hand().fingers[1].phalanges[2].radius;
  const Vec3 tip_side = p.joy_pivot + Vec3(0.06, -(p.grip_radius + radius + 0.015), 0.0);
  move_to(pointing_at(tip_side - Vec3(0, 0, 0.04)), 0.4);
  move_to(pointing_at(tip_side), 0.3);
  move_to(pointing_at(tip_side + Vec3(0, 0.03, 0)), 0.5);
  hold(0.2);
  EXPECT_GT(readings().joy_y, 0.3);
  move_to(pointing_at(tip_side - Vec3(0, 0.01, 0.05)), 0.3);
  hold(0.6);
  EXPECT_NEAR(readings().joy_y, 0.0, 0.02);
  EXPECT_NEAR(readings().joy_z, 0.0, 0.02);
  EXPECT_NEAR(readings().joy_x, 0.0, 0.02);
}

// A communication step of 10 ms is ten steps of 1 ms with the targets moving on at their
// rates within it (q_d + tau qd_d), and the inputs are left as they were set; a step that is
// not a whole number of dt is refused and changes nothing.
TEST_F(Scene, AdvanceStepsTheTargetsOnAtTheirRates) {
  hd::SceneData by_hand = data_;
  JointVector rate = JointVector::Zero();
  rate[0] = 0.2;
  rate[hd::finger_body(1, 0)] = 1.0;
  data_.qd_desired[kRight] = rate;
  const JointVector set = data_.q_desired[kRight];
  ASSERT_TRUE(hd::advance(model_, data_, 0.01));
  EXPECT_EQ(data_.q_desired[kRight], set);
  by_hand.qd_desired[kRight] = rate;
  for (int k = 1; k <= 10; ++k) {
    by_hand.q_desired[kRight] = set + (k * model_.settings.dt) * rate;
    hd::step(model_, by_hand);
  }
  EXPECT_EQ(data_.hands[kRight].q, by_hand.hands[kRight].q);
  EXPECT_EQ(data_.hands[kRight].qd, by_hand.hands[kRight].qd);
  EXPECT_GT(data_.hands[kRight].q[0], set[0]);  // it followed the moving target

  const JointVector before = data_.hands[kRight].q;
  EXPECT_FALSE(hd::advance(model_, data_, 0.0105));
  EXPECT_EQ(data_.hands[kRight].q, before);
}

// The step allocates nothing, contacts or not.
TEST_F(Scene, StepsAllocateNothing) {
  const hd::PanelParameters& p = model_.panel;
  const Vec3 cap_top = p.rtrn_rest - Vec3(0, 0, p.rtrn_half.z());
  data_.q_desired[kRight] = pointing_at(cap_top + Vec3(0, 0, 0.005));
  for (int k = 0; k < 300; ++k) hd::step(model_, data_);
  const auto before = lifeline::testing::allocation_count();
  for (int k = 0; k < 200; ++k) hd::step(model_, data_);
  EXPECT_GT(data_.contacts, 0);
  EXPECT_EQ(lifeline::testing::allocation_count(), before);
}

}  // namespace
