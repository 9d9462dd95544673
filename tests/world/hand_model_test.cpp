// world's hand: the spatial transforms against plain 6x6 matrices, the tree built from the
// parameter table (the interface's order, masses, mirror image), forward kinematics against
// composed rotations, and the analytic point Jacobian against central differences of the
// kinematics.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "random_hand.h"
#include "world/hand.h"
#include "world/kinematics.h"
#include "world/spatial.h"

namespace world = lifeline::world;
using world::JointVector;
using world::Mat3;
using world::Mat6;
using world::Side;
using world::Vec3;
using world::Vec6;
using world::testing::random_configuration;

namespace {

world::SpatialTransform random_transform(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  return {q.normalized().toRotationMatrix(), Vec3(u(rng), u(rng), u(rng))};
}

Vec6 random_vec6(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vec6 v;
  for (double& x : v) x = u(rng);
  return v;
}

Vec3 fingertip_in_palm(const world::HandKinematics& data, int finger) {
  const world::HandParameters& p = world::eva_glove_hand();
  const int distal = world::finger_body(finger, 2);
  const Vec3 tip =
      world::body_point(data, distal, Vec3(p.fingers[finger].phalanges[2].length, 0, 0));
  return world::body_rotation(data, world::kPalm).transpose() *
         (tip - world::body_origin(data, world::kPalm));
}

TEST(Spatial, TransformsAgreeWithTheirMatrices) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const world::SpatialTransform x = random_transform(rng);
    const world::SpatialTransform y = random_transform(rng);
    const Vec6 m = random_vec6(rng);
    const Mat6 xm = x.matrix();
    EXPECT_LT((x.apply_motion(m) - xm * m).norm(), 1e-14);
    EXPECT_LT((x.apply_force(m) - xm.inverse().transpose() * m).norm(), 1e-13);
    EXPECT_LT((x.inverse_motion(m) - xm.inverse() * m).norm(), 1e-13);
    EXPECT_LT((x.transpose_force(m) - xm.transpose() * m).norm(), 1e-14);
    EXPECT_LT(((y * x).matrix() - y.matrix() * xm).norm(), 1e-13);
    // Power is invariant: (X m) . (X* f) = m . f.
    const Vec6 f = random_vec6(rng);
    EXPECT_NEAR(x.apply_motion(m).dot(x.apply_force(f)), m.dot(f), 1e-14);
  }
}

TEST(HandModel, CoordinatesInIcdOrder) {
  const world::HandModel hand = world::make_hand(Side::right);
  const std::array<std::string, world::kDof> names = {"r_h.x",
                                                      "r_h.y",
                                                      "r_h.z",
                                                      "theta",
                                                      "phi",
                                                      "psi",
                                                      "thumb_metacarpal",
                                                      "thumb_proximal",
                                                      "thumb_distal",
                                                      "index_proximal",
                                                      "index_middle",
                                                      "index_distal",
                                                      "middle_proximal",
                                                      "middle_middle",
                                                      "middle_distal",
                                                      "ring_proximal",
                                                      "ring_middle",
                                                      "ring_distal",
                                                      "little_proximal",
                                                      "little_middle",
                                                      "little_distal"};
  for (int i = 0; i < world::kDof; ++i) EXPECT_EQ(names[i], hand.body(i).name) << i;
  // A chain x, y, z, then theta about z, phi about x, psi about y; fingers hang off the palm.
  const std::array<Vec3, world::kBaseDof> axes = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(),
                                                  Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY()};
  for (int i = 0; i < world::kBaseDof; ++i) {
    EXPECT_EQ(hand.parent(i), i - 1);
    EXPECT_EQ(hand.body(i).axis, axes[i]);
    EXPECT_EQ(hand.body(i).joint, i < 3 ? world::JointType::prismatic : world::JointType::revolute);
  }
  for (int f = 0; f < world::kFingerCount; ++f) {
    EXPECT_EQ(hand.parent(world::finger_body(f, 0)), world::kPalm);
    EXPECT_EQ(hand.parent(world::finger_body(f, 1)), world::finger_body(f, 0));
    EXPECT_EQ(hand.parent(world::finger_body(f, 2)), world::finger_body(f, 1));
  }
  EXPECT_TRUE(hand.supports(world::kPalm, world::finger_body(3, 2)));
  EXPECT_FALSE(hand.supports(world::finger_body(1, 0), world::finger_body(2, 2)));
}

TEST(HandModel, MassesAndLimitsArePlausible) {
  for (Side side : {Side::right, Side::left}) {
    const world::HandModel hand = world::make_hand(side);
    double total = 0.0;
    for (int i = 0; i < world::kDof; ++i) total += hand.body(i).mass;
    // About 0.48 kg of hand and 0.3 kg of glove (world/hand.cpp).
    EXPECT_GT(total, 0.6);
    EXPECT_LT(total, 1.0);
    for (int i = 0; i < world::kBaseDof; ++i) {
      EXPECT_FALSE(hand.has_lower_limit(i));
      EXPECT_FALSE(hand.has_upper_limit(i));
    }
    for (int i = world::kBaseDof; i < world::kDof; ++i) {
      EXPECT_TRUE(hand.has_lower_limit(i) && hand.has_upper_limit(i));
      EXPECT_GT(hand.body(i).mass, 0.003);
      EXPECT_LT(hand.body(i).mass, 0.03);
      EXPECT_LE(hand.body(i).lower_limit, 0.0);
      EXPECT_GT(hand.body(i).upper_limit, 0.7);
    }
  }
}

TEST(HandModel, RejectsAnInvalidTreeNamingTheBody) {
  world::HandParameters p = world::eva_glove_hand();
  p.fingers[1].phalanges[2].mass = -0.01;
  try {
    world::build_hand(p, Side::right);
    FAIL() << "a negative mass was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("index_distal"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos) << e.what();
  }
  p = world::eva_glove_hand();
  p.fingers[0].phalanges[0].lower_limit = 2.0;
  EXPECT_THROW(world::build_hand(p, Side::left), std::invalid_argument);
}

TEST(ForwardKinematics, PalmPoseIsTheZxyChain) {
  const world::HandModel hand = world::make_hand(Side::right);
  world::HandKinematics data;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    data.q = random_configuration(hand, rng);
    world::forward_kinematics(hand, data);
    // The paper's attitude: first about z by theta, then about the new x by phi, then about the
    // new y by psi.
    const Mat3 expected = world::rotation_about(Vec3::UnitZ(), data.q[3]) *
                          world::rotation_about(Vec3::UnitX(), data.q[4]) *
                          world::rotation_about(Vec3::UnitY(), data.q[5]);
    EXPECT_LT((world::body_rotation(data, world::kPalm) - expected).norm(), 1e-14);
    EXPECT_LT((world::body_origin(data, world::kPalm) - data.q.head<3>()).norm(), 1e-15);
  }
}

TEST(ForwardKinematics, FingersBendTowardThePalmOnBothHands) {
  for (Side side : {Side::right, Side::left}) {
    const world::HandModel hand = world::make_hand(side);
    world::HandKinematics data;
    world::forward_kinematics(hand, data);
    std::array<Vec3, world::kFingerCount> straight;
    for (int f = 0; f < world::kFingerCount; ++f) straight[f] = fingertip_in_palm(data, f);
    for (int i = world::kBaseDof; i < world::kDof; ++i) data.q[i] = 0.6;
    world::forward_kinematics(hand, data);
    const double thumb_side = side == Side::right ? -1.0 : 1.0;
    EXPECT_GT(thumb_side * straight[0].y(), 0.05);  // thumb on its own side
    for (int f = 0; f < world::kFingerCount; ++f) {
      const Vec3 bent = fingertip_in_palm(data, f);
      EXPECT_GT(bent.z(), straight[f].z() + 0.02) << f;  // toward the palm face, +z
      if (f > 0) {
        EXPECT_GT(straight[f].x(), 0.12) << f;  // fingers point along +x
      }
    }
    // The thumb flexes across the palm, toward the fingers.
    EXPECT_GT(-thumb_side * (fingertip_in_palm(data, 0).y() - straight[0].y()), 0.01);
  }
}

TEST(ForwardKinematics, LeftHandIsTheMirrorImageOfTheRight) {
  const world::HandModel right = world::make_hand(Side::right);
  const world::HandModel left = world::make_hand(Side::left);
  world::HandKinematics r, l;
  std::mt19937 rng(4);
  const Mat3 mirror = Vec3(1.0, -1.0, 1.0).asDiagonal();
  for (int trial = 0; trial < 10; ++trial) {
    r.q = l.q = random_configuration(right, rng);
    world::forward_kinematics(right, r);
    world::forward_kinematics(left, l);
    for (int f = 0; f < world::kFingerCount; ++f) {
      EXPECT_LT((fingertip_in_palm(l, f) - mirror * fingertip_in_palm(r, f)).norm(), 1e-15);
    }
  }
}

TEST(ForwardKinematics, PointJacobianMatchesCentralDifferences) {
  std::mt19937 rng(5);
  for (Side side : {Side::right, Side::left}) {
    const world::HandModel hand = world::make_hand(side);
    world::HandKinematics data;
    for (int trial = 0; trial < 5; ++trial) {
      data.q = random_configuration(hand, rng);
      world::forward_kinematics(hand, data);
      for (int body : {world::kPalm, world::finger_body(0, 2), world::finger_body(2, 1),
                       world::finger_body(4, 2)}) {
        const Vec3 local(0.01, -0.004, 0.006);
        const Vec3 point = world::body_point(data, body, local);
        const Vec3 direction = Vec3(0.3, -0.5, 0.8).normalized();
        const JointVector row = world::point_jacobian_row(hand, data, body, point, direction);
        JointVector numeric;
        constexpr double h = 1e-6;
        for (int j = 0; j < world::kDof; ++j) {
          world::HandKinematics plus = data, minus = data;
          plus.q[j] += h;
          minus.q[j] -= h;
          world::forward_kinematics(hand, plus);
          world::forward_kinematics(hand, minus);
          numeric[j] = direction.dot(world::body_point(plus, body, local) -
                                     world::body_point(minus, body, local)) /
                       (2.0 * h);
          if (!hand.supports(j, body)) {
            EXPECT_EQ(row[j], 0.0) << j;
          }
        }
        EXPECT_LT((row - numeric).cwiseAbs().maxCoeff(), 1e-9 * row.cwiseAbs().maxCoeff());
        data.qd = JointVector::Random();
        EXPECT_NEAR(direction.dot(world::point_velocity(hand, data, body, point)), row.dot(data.qd),
                    1e-14);
      }
    }
  }
}

}  // namespace
