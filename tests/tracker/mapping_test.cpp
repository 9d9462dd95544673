// tracker: raw readings to the paper's coordinates and back (mapping.h), checked against poses
// worked out by hand, the gimbal lock, random round trips, the glove's range against the hand
// table's limits, and angle continuity along a stream.
#include "mapping.h"

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "world/hand.h"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

namespace tk = lifeline::tracker;
namespace world = lifeline::world;

namespace {

using Mat3 = Eigen::Matrix3d;
using Quat = std::array<double, 4>;

constexpr double kPi = std::numbers::pi;
constexpr int kLeft = 0, kRight = 1;

// Hamilton product, written out so that the tests do not lean on the code under test.
Quat multiply(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}
Quat about_x(double a) {
  return {std::cos(a / 2), std::sin(a / 2), 0, 0};
}
Quat about_y(double a) {
  return {std::cos(a / 2), 0, std::sin(a / 2), 0};
}
Quat about_z(double a) {
  return {std::cos(a / 2), 0, 0, std::sin(a / 2)};
}

Mat3 matrix(const Quat& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}
Mat3 hand_rotation(double theta, double phi, double psi) {  // docs/interfaces.md: Rz Rx Ry
  return matrix(multiply(multiply(about_z(theta), about_x(phi)), about_y(psi)));
}
Mat3 head_rotation(double yaw, double pitch, double roll) {  // docs/interfaces.md: Rz Ry Rx
  return matrix(multiply(multiply(about_z(yaw), about_y(pitch)), about_x(roll)));
}
Quat quat(const Mat3& r) {
  const Eigen::Quaterniond q(r);
  return {q.w(), q.x(), q.y(), q.z()};
}

// a - b folded into (-pi, pi].
double angle_difference(double a, double b) {
  return std::remainder(a - b, 2 * kPi);
}

double flex_lower(int j) {
  return world::eva_glove_hand().fingers[j / 3].phalanges[j % 3].lower_limit;
}
double flex_upper(int j) {
  return world::eva_glove_hand().fingers[j / 3].phalanges[j % 3].upper_limit;
}

// ---- Hand poses worked out by hand -----------------------------------------------------------

TEST(Figure2Mapping, MountIsFourCentimetresForwardFiveOffTheBackTiltedAboutY) {
  const auto& m = tk::figure2_mapping();
  for (int side : {kLeft, kRight}) {
    EXPECT_DOUBLE_EQ(m.mount[side].translation[0], 0.04);
    EXPECT_DOUBLE_EQ(m.mount[side].translation[1], 0.0);
    EXPECT_DOUBLE_EQ(m.mount[side].translation[2], -0.05);
    // 20 deg about y: a rotation about the mirror plane's normal is its own mirror image.
    EXPECT_NEAR(m.mount[side].rotation[0], std::cos(kPi / 18), 1e-15);
    EXPECT_NEAR(m.mount[side].rotation[2], std::sin(kPi / 18), 1e-15);
  }
}

TEST(Mirrored, IsTheMountSeenInTheXzMirror) {
  const tk::ControllerMount right{{0.03, 0.02, -0.05}, quat(hand_rotation(0.4, -0.3, 0.2))};
  const tk::ControllerMount left = tk::mirrored(right);
  // M (R p + t) = (M R M)(M p) + M t for every point p of the controller.
  const Mat3 mirror = Eigen::Vector3d(1, -1, 1).asDiagonal();
  const Eigen::Vector3d p(0.01, -0.07, 0.02);
  const Eigen::Vector3d t_right(right.translation.data()), t_left(left.translation.data());
  const Eigen::Vector3d expected = mirror * (matrix(right.rotation) * p + t_right);
  const Eigen::Vector3d actual = matrix(left.rotation) * (mirror * p) + t_left;
  EXPECT_NEAR((expected - actual).norm(), 0.0, 1e-15);
}

TEST(ToOperatorPose, HandTurnedQuarterAboutZ) {
  // The right hand at r_h = (0.3, 0.1, 0.05), turned 90 deg about z (fingers toward +y). The
  // controller: R_ctrl = Rz(90) Ry(20) = (c45 c10, -s45 s10, c45 s10, s45 c10), and p_ctrl =
  // r_h + Rz(90) (0.04, 0, -0.05) = r_h + (0, 0.04, -0.05) = (0.3, 0.14, 0).
  const double c45 = std::cos(kPi / 4), s45 = std::sin(kPi / 4);
  const double c10 = std::cos(kPi / 18), s10 = std::sin(kPi / 18);
  tk::DeviceReadings d;
  d.controller[kRight].position = {0.3, 0.14, 0.0};
  d.controller[kRight].orientation = {c45 * c10, -s45 * s10, c45 * s10, s45 * c10};
  const tk::OperatorPose p = tk::to_operator_pose(d, tk::figure2_mapping());
  const auto& q = p.qd[kRight];
  EXPECT_NEAR(q[0], 0.3, 1e-15);
  EXPECT_NEAR(q[1], 0.1, 1e-15);
  EXPECT_NEAR(q[2], 0.05, 1e-15);
  EXPECT_NEAR(q[3], kPi / 2, 1e-15);
  EXPECT_NEAR(q[4], 0.0, 1e-15);
  EXPECT_NEAR(q[5], 0.0, 1e-15);
}

TEST(ToOperatorPose, LeftHandLevelController) {
  // A level left hand at the origin: the controller, tilted 20 deg about y, sits at the mount's
  // offset; an identity controller instead means a hand pitched -20 deg about y.
  const auto& m = tk::figure2_mapping();
  tk::DeviceReadings d;
  d.controller[kLeft].position = {0.04, 0.0, -0.05};
  d.controller[kLeft].orientation = about_y(kPi / 9);
  tk::OperatorPose p = tk::to_operator_pose(d, m);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(p.qd[kLeft][i], 0.0, 1e-15) << i;

  d.controller[kLeft].orientation = {1, 0, 0, 0};
  p = tk::to_operator_pose(d, m);
  EXPECT_NEAR(p.qd[kLeft][3], 0.0, 1e-15);
  EXPECT_NEAR(p.qd[kLeft][4], 0.0, 1e-15);
  EXPECT_NEAR(p.qd[kLeft][5], -kPi / 9, 1e-15);
}

// The hand's rotation that the devices' readings imply (M1).
Mat3 implied_hand_rotation(const tk::DeviceReadings& d, int side) {
  const auto& m = tk::figure2_mapping();
  return matrix(d.controller[side].orientation) * matrix(m.mount[side].rotation).transpose();
}

tk::DeviceReadings holding_hand(const Mat3& r_hand, int side) {
  tk::DeviceReadings d;
  d.controller[side].orientation =
      quat(r_hand * matrix(tk::figure2_mapping().mount[side].rotation));
  return d;
}

TEST(ToOperatorPose, GimbalLockPutsTheTurnIntoTheta) {
  for (const double phi : {kPi / 2, -kPi / 2}) {
    const Mat3 r = hand_rotation(0.7, phi, 0.3);
    const tk::DeviceReadings d = holding_hand(r, kRight);
    const auto q = tk::to_operator_pose(d, tk::figure2_mapping()).qd[kRight];
    for (int i = 3; i < 6; ++i) ASSERT_TRUE(std::isfinite(q[i]));
    EXPECT_NEAR(q[4], phi, 1e-12);
    EXPECT_EQ(q[5], 0.0);
    // theta + psi (phi = 90 deg) or theta - psi (phi = -90 deg) is what is defined.
    EXPECT_NEAR(angle_difference(q[3], phi > 0 ? 1.0 : 0.4), 0.0, 1e-12);
    const Mat3 back = hand_rotation(q[3], q[4], q[5]);
    EXPECT_NEAR((back - implied_hand_rotation(d, kRight)).norm(), 0.0, 1e-12);
  }
}

TEST(ToOperatorPose, GimbalLockKeepsThePreviousPsi) {
  tk::OperatorPose previous;
  previous.qd[kRight][3] = 0.6;
  previous.qd[kRight][4] = kPi / 2 - 0.01;
  previous.qd[kRight][5] = 0.25;
  const Mat3 r = hand_rotation(0.7, kPi / 2, 0.3);
  const tk::DeviceReadings d = holding_hand(r, kRight);
  const auto q = tk::to_operator_pose(d, tk::figure2_mapping(), &previous).qd[kRight];
  EXPECT_NEAR(q[5], 0.25, 1e-12);
  EXPECT_NEAR(q[3], 0.75, 1e-12);
  EXPECT_NEAR((hand_rotation(q[3], q[4], q[5]) - implied_hand_rotation(d, kRight)).norm(), 0.0,
              1e-12);
}

TEST(ToOperatorPose, NextToTheLockTheRotationIsStillReproduced) {
  for (const double off : {1e-5, 1e-8, 1e-10, 1e-13}) {
    const tk::DeviceReadings d = holding_hand(hand_rotation(-2.0, kPi / 2 - off, 1.1), kRight);
    const auto q = tk::to_operator_pose(d, tk::figure2_mapping()).qd[kRight];
    EXPECT_NEAR((hand_rotation(q[3], q[4], q[5]) - implied_hand_rotation(d, kRight)).norm(), 0.0,
                1e-12)
        << off;
  }
}

// ---- Fingers ---------------------------------------------------------------------------------

TEST(ToOperatorPose, FlexSpansEachJointsLimits) {
  const auto& m = tk::figure2_mapping();
  tk::DeviceReadings d;
  for (int side : {kLeft, kRight}) d.flex[side].fill(0.0);
  tk::OperatorPose p = tk::to_operator_pose(d, m);
  for (int side : {kLeft, kRight}) {
    for (int j = 0; j < tk::kGloveJoints; ++j) EXPECT_EQ(p.qd[side][6 + j], flex_lower(j)) << j;
  }
  for (int side : {kLeft, kRight}) d.flex[side].fill(1.0);
  p = tk::to_operator_pose(d, m);
  for (int side : {kLeft, kRight}) {
    for (int j = 0; j < tk::kGloveJoints; ++j) EXPECT_EQ(p.qd[side][6 + j], flex_upper(j)) << j;
  }
  d.flex[kRight].fill(0.5);
  p = tk::to_operator_pose(d, m);
  for (int j = 0; j < tk::kGloveJoints; ++j) {
    EXPECT_NEAR(p.qd[kRight][6 + j], 0.5 * (flex_lower(j) + flex_upper(j)), 1e-15) << j;
  }
}

TEST(ToOperatorPose, FlexOutsideTheGlovesRangeIsClipped) {
  tk::DeviceReadings d;
  d.flex[kLeft][0] = -0.3;
  d.flex[kLeft][1] = 1.7;
  d.flex[kLeft][2] = std::nan("");
  d.flex[kLeft][3] = std::numeric_limits<double>::infinity();
  const auto q = tk::to_operator_pose(d, tk::figure2_mapping()).qd[kLeft];
  EXPECT_EQ(q[6], flex_lower(0));
  EXPECT_EQ(q[7], flex_upper(1));
  EXPECT_EQ(q[8], flex_lower(2));
  EXPECT_EQ(q[9], flex_upper(3));
}

// ---- Head ------------------------------------------------------------------------------------

TEST(ToOperatorPose, HeadAnglesOfKnownQuaternions) {
  const auto head = [](const Quat& q) {
    tk::DeviceReadings d;
    d.headset = q;
    return tk::to_operator_pose(d, tk::figure2_mapping()).head;
  };
  const auto expect_head = [](const std::array<double, 3>& h, double yaw, double pitch,
                              double roll) {
    EXPECT_NEAR(h[0], yaw, 1e-14);
    EXPECT_NEAR(h[1], pitch, 1e-14);
    EXPECT_NEAR(h[2], roll, 1e-14);
  };
  expect_head(head({1, 0, 0, 0}), 0, 0, 0);
  expect_head(head(about_z(kPi / 2)), kPi / 2, 0, 0);  // looks right
  expect_head(head(about_y(kPi / 6)), 0, kPi / 6, 0);
  expect_head(head(about_x(-0.7)), 0, 0, -0.7);
  expect_head(head(multiply(multiply(about_z(-2.5), about_y(0.4)), about_x(1.2))), -2.5, 0.4, 1.2);
  // A slightly drifted (non-unit) sample reads as its unit quaternion.
  Quat q = multiply(about_z(0.3), about_y(-0.2));
  for (double& c : q) c *= 1.004;
  expect_head(head(q), 0.3, -0.2, 0);
  expect_head(head({0, 0, 0, 0}), 0, 0, 0);  // no reading: straight ahead
}

TEST(ToOperatorPose, HeadAtPitchNinetyPutsTheTurnIntoYaw) {
  for (const double pitch : {kPi / 2, -kPi / 2}) {
    tk::DeviceReadings d;
    d.headset = quat(head_rotation(0.5, pitch, 0.2));
    const auto h = tk::to_operator_pose(d, tk::figure2_mapping()).head;
    EXPECT_NEAR(h[1], pitch, 1e-12);
    EXPECT_EQ(h[2], 0.0);
    // yaw - roll (pitch = 90 deg) or yaw + roll (pitch = -90 deg) is what is defined.
    EXPECT_NEAR(angle_difference(h[0], pitch > 0 ? 0.3 : 0.7), 0.0, 1e-12);
    EXPECT_NEAR((head_rotation(h[0], h[1], h[2]) - matrix(d.headset)).norm(), 0.0, 1e-12);
  }
}

// ---- Round trips -----------------------------------------------------------------------------

TEST(RoundTrip, RandomPosesThroughTheDevicesAndBack) {
  const auto& m = tk::figure2_mapping();
  std::mt19937_64 rng(20240501);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  for (int n = 0; n < 2000; ++n) {
    tk::OperatorPose p;
    for (int side : {kLeft, kRight}) {
      auto& q = p.qd[side];
      for (int i = 0; i < 3; ++i) q[i] = uniform(-0.6, 0.6);
      q[3] = uniform(-kPi, kPi);
      q[4] = uniform(-1.55, 1.55);
      q[5] = uniform(-kPi, kPi);
      for (int j = 0; j < tk::kGloveJoints; ++j) q[6 + j] = uniform(flex_lower(j), flex_upper(j));
    }
    p.head = {uniform(-kPi, kPi), uniform(-1.55, 1.55), uniform(-kPi, kPi)};

    const tk::DeviceReadings d = tk::to_device_readings(p, m);
    const tk::OperatorPose back = tk::to_operator_pose(d, m);
    for (int side : {kLeft, kRight}) {
      for (int i = 0; i < 21; ++i) {
        const double diff = i >= 3 && i < 6 ? angle_difference(back.qd[side][i], p.qd[side][i])
                                            : back.qd[side][i] - p.qd[side][i];
        ASSERT_NEAR(diff, 0.0, 1e-12)
            << "sample " << n << " side " << side << " q[" << i + 1 << "]";
      }
    }
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(angle_difference(back.head[i], p.head[i]), 0.0, 1e-12) << n << " head " << i;
    }
  }
}

TEST(RoundTrip, RandomReadingsThroughTheCoordinatesAndBack) {
  const auto& m = tk::figure2_mapping();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto random_rotation = [&] {
    Quat q{normal(rng), normal(rng), normal(rng), normal(rng)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double s = q[0] < 0 ? -1.0 : 1.0;  // the w >= 0 sign to_device_readings gives
    for (double& c : q) c *= s / n;
    return q;
  };
  for (int n = 0; n < 2000; ++n) {
    tk::DeviceReadings d;
    d.headset = random_rotation();
    for (int side : {kLeft, kRight}) {
      for (double& c : d.controller[side].position) c = normal(rng) * 0.3;
      d.controller[side].orientation = random_rotation();
      for (double& f : d.flex[side]) f = unit(rng);
    }
    const tk::DeviceReadings back = tk::to_device_readings(tk::to_operator_pose(d, m), m);
    for (int i = 0; i < 4; ++i) ASSERT_NEAR(back.headset[i], d.headset[i], 1e-12) << n;
    for (int side : {kLeft, kRight}) {
      for (int i = 0; i < 3; ++i) {
        ASSERT_NEAR(back.controller[side].position[i], d.controller[side].position[i], 1e-12);
      }
      for (int i = 0; i < 4; ++i) {
        ASSERT_NEAR(back.controller[side].orientation[i], d.controller[side].orientation[i], 1e-12);
      }
      for (int j = 0; j < tk::kGloveJoints; ++j) {
        ASSERT_NEAR(back.flex[side][j], d.flex[side][j], 1e-12);
      }
    }
  }
}

// ---- Continuity along a stream ---------------------------------------------------------------

TEST(Continuity, HandTurningThroughPiIsUnwrapped) {
  const auto& m = tk::figure2_mapping();
  tk::OperatorPose previous;
  bool first = true;
  for (int k = 0; k <= 400; ++k) {
    const double theta = -1.0 + 0.05 * k;  // from -1 to 19 rad: through pi several times
    const tk::DeviceReadings d = holding_hand(hand_rotation(theta, 0.3, -0.2), kLeft);
    const tk::OperatorPose p = tk::to_operator_pose(d, m, first ? nullptr : &previous);
    ASSERT_NEAR(p.qd[kLeft][3], theta, 1e-12) << k;
    ASSERT_NEAR(p.qd[kLeft][4], 0.3, 1e-12) << k;
    ASSERT_NEAR(p.qd[kLeft][5], -0.2, 1e-12) << k;
    previous = p;
    first = false;
  }
  // Without the previous pose the same rotation is the principal one.
  const tk::DeviceReadings d = holding_hand(hand_rotation(19.0, 0.3, -0.2), kLeft);
  EXPECT_NEAR(tk::to_operator_pose(d, m).qd[kLeft][3], 19.0 - 6 * kPi, 1e-12);
}

TEST(Continuity, HeadYawingRoundAndRound) {
  const auto& m = tk::figure2_mapping();
  tk::OperatorPose previous;
  for (int k = 0; k <= 300; ++k) {
    const double yaw = -0.07 * k;
    tk::DeviceReadings d;
    d.headset = quat(head_rotation(yaw, -0.4, 0.1));
    const tk::OperatorPose p = tk::to_operator_pose(d, m, k == 0 ? nullptr : &previous);
    ASSERT_NEAR(p.head[0], yaw, 1e-12) << k;
    ASSERT_NEAR(p.head[1], -0.4, 1e-12) << k;
    ASSERT_NEAR(p.head[2], 0.1, 1e-12) << k;
    previous = p;
  }
}

TEST(Continuity, HandFlippingThroughTheGimbalLockGoesOnInPhi) {
  // phi from 0 to 3 rad, through 90 deg: the principal branch would flip theta and psi by pi
  // there; the stream goes on along phi instead, every sample the input rotation.
  const auto& m = tk::figure2_mapping();
  tk::OperatorPose previous;
  for (int k = 0; k <= 60; ++k) {
    const double phi = 0.05 * k;
    const tk::DeviceReadings d = holding_hand(hand_rotation(0.2, phi, 0.1), kRight);
    const tk::OperatorPose p = tk::to_operator_pose(d, m, k == 0 ? nullptr : &previous);
    const auto& q = p.qd[kRight];
    ASSERT_NEAR((hand_rotation(q[3], q[4], q[5]) - implied_hand_rotation(d, kRight)).norm(), 0.0,
                1e-12)
        << k;
    ASSERT_NEAR(q[3], 0.2, 1e-9) << k;
    ASSERT_NEAR(q[4], phi, 1e-9) << k;
    ASSERT_NEAR(q[5], 0.1, 1e-9) << k;
    previous = p;
  }
}

// ---- Per-step cost ---------------------------------------------------------------------------

TEST(Mapping, AllocatesNothing) {
  const auto& m = tk::figure2_mapping();
  tk::DeviceReadings d = holding_hand(hand_rotation(0.3, 0.2, 0.1), kRight);
  tk::OperatorPose p = tk::to_operator_pose(d, m);
  const long before = lifeline::testing::allocation_count();
  for (int k = 0; k < 1000; ++k) {
    p = tk::to_operator_pose(d, m, &p);
    d = tk::to_device_readings(p, m);
  }
  EXPECT_EQ(lifeline::testing::allocation_count(), before);
}

}  // namespace
