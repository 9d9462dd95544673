// hand_dynamics: the spatial cross products; ABA (2) against M^-1 (tau - C qd - g) from CRBA
// and RNEA; the gimbal lock of the z-x-y base at phi = +-90 deg; energy and the prismatic
// base's momentum under the paper's semi-implicit Euler (3), (6); PD torques (7); one-sided
// joint limits through (4), (5); and no allocation on the per-step path.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "allocation_counter.h"
#include "articulated_body.h"
#include "crba.h"
#include "hand_data.h"
#include "random_hand.h"
#include "rnea.h"
#include "semi_implicit_euler.h"

namespace hd = lifeline::hand_dynamics;
using hd::JointMatrix;
using hd::JointVector;
using hd::Side;
using hd::Vec3;
using lifeline::testing::allocation_count;
using lifeline::world::testing::random_configuration;
using lifeline::world::testing::random_rates;

namespace {

constexpr double kPi = std::numbers::pi;

// Torques that give accelerations of order 10 on every coordinate, light phalanges included.
JointVector random_torques(const JointMatrix& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  JointVector tau;
  for (int i = 0; i < hd::kDof; ++i) tau[i] = 10.0 * m(i, i) * u(rng);
  return tau;
}

// The reference: qdd = M^-1 (tau - h), h = C qd + g from RNEA at qdd = 0, M from CRBA.
JointVector reference_acceleration(const hd::HandModel& model, const JointVector& q,
                                   const JointVector& qd, const JointVector& tau,
                                   const Vec3& gravity) {
  const JointMatrix m = hd::mass_matrix(model, q);
  const JointVector bias = hd::inverse_dynamics(model, q, qd, JointVector::Zero(), gravity);
  return m.ldlt().solve(tau - bias);
}

double kinetic_energy(const hd::HandModel& model, const hd::HandData& data) {
  return 0.5 * data.qd.dot(hd::mass_matrix(model, data.q) * data.qd);
}

Vec3 base_momentum(const hd::HandModel& model, const hd::HandData& data) {
  return (hd::mass_matrix(model, data.q) * data.qd).head<3>();
}

hd::Vec6 random_vec6(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  hd::Vec6 v;
  for (double& x : v) x = u(rng);
  return v;
}

// The motion algebra of the recursions (spatial.h) against plain 6x6 matrices.
TEST(Spatial, CrossProductsAndRigidBodyInertia) {
  std::mt19937 rng(2);
  const hd::Vec6 v = random_vec6(rng);
  const hd::Vec6 m = random_vec6(rng);
  hd::Mat6 crm;
  crm << hd::skew(v.head<3>()), hd::Mat3::Zero(), hd::skew(v.tail<3>()), hd::skew(v.head<3>());
  EXPECT_LT((hd::cross_motion(v, m) - crm * m).norm(), 1e-15);
  EXPECT_LT((hd::cross_force(v, m) + crm.transpose() * m).norm(), 1e-15);
  // A point mass at c: kinetic energy 1/2 m |v + w x c|^2 from the spatial inertia.
  const Vec3 c(0.1, -0.2, 0.3);
  const hd::Mat6 inertia = hd::rigid_body_inertia(2.0, c, hd::Mat3::Zero());
  const Vec3 point_velocity = v.tail<3>() + v.head<3>().cross(c);
  EXPECT_NEAR(0.5 * v.dot(inertia * v), 0.5 * 2.0 * point_velocity.squaredNorm(), 1e-14);
}

TEST(ArticulatedBody, MatchesCrbaAndRneaOnRandomStates) {
  std::mt19937 rng(11);
  for (Side side : {Side::right, Side::left}) {
    const hd::HandModel hand = hd::make_hand(side);
    hd::HandData data;
    double worst = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
      data.q = random_configuration(hand, rng);
      data.qd = random_rates(rng);
      const JointVector tau = random_torques(hd::mass_matrix(hand, data.q), rng);
      const Vec3 gravity = trial % 2 ? Vec3(0.3, -9.81, 1.2) : Vec3::Zero();
      hd::forward_dynamics(hand, data, tau, gravity);
      const JointVector expected = reference_acceleration(hand, data.q, data.qd, tau, gravity);
      worst = std::max(worst, (data.qdd - expected).norm() / expected.norm());
      // And back: RNEA of ABA's answer gives the torques that went in.
      const JointVector tau_back = hd::inverse_dynamics(hand, data.q, data.qd, data.qdd, gravity);
      EXPECT_LT((tau_back - tau).norm(), 1e-12 * tau.norm());
    }
    EXPECT_LT(worst, 1e-10);
  }
}

TEST(ArticulatedBody, MassMatrixIsSymmetricPositiveDefinite) {
  const hd::HandModel hand = hd::make_hand(Side::right);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    const JointMatrix m = hd::mass_matrix(hand, random_configuration(hand, rng));
    EXPECT_EQ((m - m.transpose()).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<JointMatrix>(m).eigenvalues().minCoeff(), 0.0);
  }
}

// At phi = +-90 deg the theta and psi axes line up: without the wrist armature M is singular
// (the motion theta_dot = -psi_dot moves no mass) and ABA's d_theta is 0. With it, ABA is
// finite, agrees with CRBA and RNEA, and is continuous as phi approaches the lock.
TEST(ArticulatedBody, FiniteAtTheGimbalLock) {
  std::mt19937 rng(13);
  hd::HandParameters no_armature = hd::eva_glove_hand();
  no_armature.wrist_armature = 0.0;
  const hd::HandModel bare = hd::build_hand(no_armature, Side::right);
  const hd::HandModel hand = hd::make_hand(Side::right);
  for (double phi : {kPi / 2, -kPi / 2}) {
    for (int trial = 0; trial < 5; ++trial) {
      hd::HandData data;
      data.q = random_configuration(hand, rng);
      data.q[4] = phi;
      data.qd = random_rates(rng);
      const Eigen::Vector<double, hd::kDof> bare_eigen =
          Eigen::SelfAdjointEigenSolver<JointMatrix>(hd::mass_matrix(bare, data.q)).eigenvalues();
      EXPECT_LT(bare_eigen.minCoeff(), 1e-12 * bare_eigen.maxCoeff()) << "the lock is real";

      const JointVector tau = random_torques(hd::mass_matrix(hand, data.q), rng);
      hd::forward_dynamics(hand, data, tau);
      ASSERT_TRUE(data.qdd.allFinite());
      const JointVector expected = reference_acceleration(hand, data.q, data.qd, tau, Vec3::Zero());
      EXPECT_LT((data.qdd - expected).norm(), 1e-10 * expected.norm());
      for (int i = 0; i < hd::kDof; ++i) {
        EXPECT_TRUE(std::isfinite(data.inverse_joint_inertia[i]));
        EXPECT_GT(data.inverse_joint_inertia[i], 0.0);
      }

      // Approaching the lock: the answer converges to the one at the lock.
      const JointVector at_lock = data.qdd;
      double previous = kPi;
      for (int k = 2; k <= 12; k += 2) {
        hd::HandData near = data;
        near.q[4] = phi - std::copysign(std::pow(10.0, -k), phi);
        hd::forward_dynamics(hand, near, tau);
        ASSERT_TRUE(near.qdd.allFinite());
        const double change = (near.qdd - at_lock).norm() / at_lock.norm();
        EXPECT_LT(change, std::max(previous, 1e-12));
        previous = change;
      }
      EXPECT_LT(previous, 1e-9);
    }
  }
}

// The explicit PD step (7) holds a pose at the lock itself: the wrist armature keeps the
// motion that moves no mass stable for the wrist gains (dt kd / armature = 0.8 < 2).
TEST(SemiImplicitEuler, PdHoldsAPoseAtTheGimbalLock) {
  const hd::HandModel hand = hd::make_hand(Side::left);
  const hd::PdGains gains = hd::explicit_gains();
  for (double phi : {kPi / 2, -kPi / 2}) {
    JointVector target = JointVector::Constant(0.3);
    target.head<hd::kBaseDof>() << 0.2, 0.1, -0.1, 0.5, phi, -0.4;
    hd::HandData data;
    data.q = target;
    data.q[3] -= 0.2;
    data.q[4] -= std::copysign(0.1, phi);
    data.q[5] += 0.3;
    hd::ConstraintRows rows;
    const hd::StepSettings settings;
    for (int n = 0; n < 3000; ++n) {
      rows.clear();
      hd::step(hand, data, hd::pd_torques(gains, data, target, JointVector::Zero()), rows,
               settings);
      ASSERT_TRUE(data.q.allFinite()) << n;
    }
    // The palm reaches the target attitude (theta and psi alone are not determined at the lock,
    // only their combination is).
    hd::HandData expected;
    expected.q = target;
    hd::forward_kinematics(hand, data);
    hd::forward_kinematics(hand, expected);
    EXPECT_LT((hd::body_rotation(data, hd::kPalm) - hd::body_rotation(expected, hd::kPalm)).norm(),
              1e-3);
    EXPECT_LT(data.qd.norm(), 1e-3);
  }
}

// With no gravity, torques, damping or constraints the kinetic energy 1/2 qd^T M qd is an
// invariant; semi-implicit Euler keeps it to O(dt).
TEST(SemiImplicitEuler, KineticEnergyDriftIsSmallAndShrinksWithDt) {
  const hd::HandModel hand = hd::make_hand(Side::right);
  std::mt19937 rng(14);
  hd::HandData start;
  start.q = random_configuration(hand, rng);
  start.qd = random_rates(rng);
  const double energy = kinetic_energy(hand, start);
  hd::StepSettings settings;
  settings.joint_limits = false;
  hd::ConstraintRows rows;
  std::vector<double> drift;
  constexpr double kDuration = 0.4;
  for (double dt : {4e-4, 2e-4, 1e-4}) {
    settings.dt = dt;
    hd::HandData data = start;
    const long steps = std::lround(kDuration / dt);
    for (long n = 0; n < steps; ++n) hd::step(hand, data, JointVector::Zero(), rows, settings);
    drift.push_back(std::abs(kinetic_energy(hand, data) - energy) / energy);
  }
  EXPECT_LT(drift.back(), 1e-3);
  EXPECT_LT(drift[1], 0.75 * drift[0]);
  EXPECT_LT(drift[2], 0.75 * drift[1]);
}

// Nothing acts along the prismatic base coordinates and the kinetic energy does not depend on
// them, so their generalized momentum (M qd)[0..2] (the hand's linear momentum in CCS) is
// conserved, while the fingers and wrist swing freely.
TEST(SemiImplicitEuler, BaseMomentumIsConserved) {
  const hd::HandModel hand = hd::make_hand(Side::left);
  std::mt19937 rng(15);
  hd::HandData start;
  start.q = random_configuration(hand, rng);
  start.qd = random_rates(rng);
  const Vec3 momentum = base_momentum(hand, start);
  hd::StepSettings settings;
  settings.joint_limits = false;
  hd::ConstraintRows rows;
  std::vector<double> drift;
  for (double dt : {4e-4, 2e-4, 1e-4}) {
    settings.dt = dt;
    hd::HandData data = start;
    const long steps = std::lround(0.4 / dt);
    for (long n = 0; n < steps; ++n) hd::step(hand, data, JointVector::Zero(), rows, settings);
    // The base itself moved: the momentum is carried by a real motion, not by rest.
    EXPECT_GT((data.q.head<3>() - start.q.head<3>()).norm(), 1e-3);
    drift.push_back((base_momentum(hand, data) - momentum).norm() / momentum.norm());
  }
  EXPECT_LT(drift.back(), 1e-3);
  EXPECT_LT(drift[1], 0.75 * drift[0]);
  EXPECT_LT(drift[2], 0.75 * drift[1]);
}

// (7) with constant targets: the hand settles on them, and V = T + 1/2 sum kp e^2 never grows
// by more than rounding over the run as a whole.
TEST(SemiImplicitEuler, PdTorquesSettleOnTheTargets) {
  const hd::HandModel hand = hd::make_hand(Side::right);
  const hd::PdGains gains = hd::explicit_gains();
  JointVector target = JointVector::Zero();
  target << 0.3, -0.1, 0.05, 0.4, -0.3, 0.2, 0.3, 0.4, 0.3, 0.6, 0.7, 0.5, 0.5, 0.6, 0.4, 0.4, 0.5,
      0.3, 0.3, 0.4, 0.2;
  hd::HandData data;
  hd::ConstraintRows rows;
  hd::StepSettings settings;
  const auto lyapunov = [&] {
    const JointVector e = data.q - target;
    return kinetic_energy(hand, data) + 0.5 * e.dot(gains.stiffness.cwiseProduct(e));
  };
  const double v0 = lyapunov();
  for (int n = 0; n < 2000; ++n) {
    rows.clear();
    hd::step(hand, data, hd::pd_torques(gains, data, target, JointVector::Zero()), rows, settings);
    ASSERT_TRUE(data.q.allFinite()) << n;
  }
  EXPECT_LT(lyapunov(), 1e-3 * v0);
  EXPECT_LT((data.q - target).cwiseAbs().maxCoeff(), 0.01);
}

// A finger driven past its flexion limit stops there: the limit row of (4) lets it reach the
// limit and no further, and the other fingers are not held back.
TEST(SemiImplicitEuler, JointLimitStopsAFingerAtTheLimit) {
  const hd::HandModel hand = hd::make_hand(Side::right);
  const int index_mcp = hd::finger_body(1, 0);
  const int middle_mcp = hd::finger_body(2, 0);
  const hd::PdGains gains = hd::explicit_gains();
  JointVector target = JointVector::Constant(0.2);
  target.head<hd::kBaseDof>().setZero();
  target[index_mcp] = 2.5;   // beyond the upper limit 1.40
  target[middle_mcp] = 1.0;  // within
  hd::HandData data;
  hd::ConstraintRows rows;
  hd::StepSettings settings;
  int limited_steps = 0;
  double highest = 0.0;
  for (int n = 0; n < 1000; ++n) {
    rows.clear();
    const hd::StepReport report = hd::step(
        hand, data, hd::pd_torques(gains, data, target, JointVector::Zero()), rows, settings);
    EXPECT_TRUE(report.solver.converged);
    if (report.constraint_rows > 0) ++limited_steps;
    highest = std::max(highest, data.q[index_mcp]);
  }
  const double upper = hand.body(index_mcp).upper_limit;
  EXPECT_GT(limited_steps, 100);
  EXPECT_LT(highest, upper + 1e-9);
  EXPECT_NEAR(data.q[index_mcp], upper, 1e-6);
  EXPECT_NEAR(data.q[middle_mcp], 1.0, 0.02);
}

// The hand pressed down by (7) onto a ledge under the four fingertips (the obstacle is z >
// z_ledge there; its outward normal is -z). Contacts are added speculatively within 5 mm, each
// warm-started from the same fingertip's last impulses. The tips never sink into the ledge,
// friction stays in the cone, and at rest the ledge carries exactly the PD force on r_h.z.
TEST(SemiImplicitEuler, FingertipsRestOnALedge) {
  const hd::HandModel hand = hd::make_hand(Side::right);
  const hd::HandParameters& p = hd::eva_glove_hand();
  const hd::PdGains gains = hd::explicit_gains();
  JointVector target = JointVector::Zero();
  target[2] = 0.02;  // 1 cm past the ledge
  constexpr double kLedge = 0.01;
  constexpr double kMu = 0.8;
  hd::HandData data;
  hd::ConstraintRows rows;
  hd::StepSettings settings;
  // Pressed flat, the fingers sit on their extension limits as well as on the ledge: rows that
  // depend on each other, a singular A, on which PGS converges slowly (0.1 mm/s after 300
  // sweeps at worst here).
  settings.solver.tolerance = 1e-8;
  settings.solver.max_sweeps = 300;
  std::array<Eigen::Vector3d, 4> last_impulse{};
  std::array<int, 4> row_of{};
  double deepest = 0.0;
  for (int n = 0; n < 2000; ++n) {
    rows.clear();
    hd::forward_kinematics(hand, data);
    for (int f = 1; f < hd::kFingerCount; ++f) {
      const int tip = hd::finger_body(f, 2);
      const Vec3 point = hd::body_point(data, tip, Vec3(p.fingers[f].phalanges[2].length, 0, 0));
      const double gap = kLedge - point.z();
      deepest = std::max(deepest, -gap);
      row_of[f - 1] = -1;
      if (gap > 0.005) continue;
      const double bias = (gap >= 0.0 ? gap : 0.2 * gap) / settings.dt;
      const int row = hd::add_contact(rows, {.hand = 0, .a = tip}, hand, data,
                                      {tip, point, -Vec3::UnitZ(), bias}, kMu);
      rows.impulse.segment<3>(row) = last_impulse[f - 1];
      row_of[f - 1] = row;
    }
    const hd::StepReport report = hd::step(
        hand, data, hd::pd_torques(gains, data, target, JointVector::Zero()), rows, settings);
    ASSERT_TRUE(data.q.allFinite()) << n;
    EXPECT_LE(report.solver.residual, 1e-4) << n;
    for (int f = 0; f < 4; ++f) {
      last_impulse[f] = row_of[f] >= 0 ? Eigen::Vector3d(rows.impulse.segment<3>(row_of[f]))
                                       : Eigen::Vector3d::Zero();
      EXPECT_LE(last_impulse[f].tail<2>().norm(), kMu * last_impulse[f][0] + 1e-15);
    }
  }
  EXPECT_LT(deepest, 1e-5);
  double normal_force = 0.0;
  for (const Eigen::Vector3d& impulse : last_impulse) {
    EXPECT_GT(impulse[0], 0.0);  // every fingertip bears on the ledge
    normal_force += impulse[0] / settings.dt;
  }
  const double push = gains.stiffness[2] * (target[2] - data.q[2]);
  EXPECT_GT(push, 0.1);
  EXPECT_NEAR(normal_force, push, 1e-3 * push);
}

// The per-step path (kinematics, ABA, a contact and limits, Delassus, PGS, the step) allocates
// nothing.
TEST(SemiImplicitEuler, StepAllocatesNothing) {
  const hd::HandModel hand = hd::make_hand(Side::right);
  std::mt19937 rng(16);
  hd::HandData data;
  data.q = random_configuration(hand, rng);
  data.qd = random_rates(rng);
  hd::ConstraintRows rows;
  hd::StepSettings settings;
  const hd::PdGains gains = hd::explicit_gains();
  const JointVector target = JointVector::Constant(0.1);
  const long before = allocation_count();
  for (int n = 0; n < 50; ++n) {
    rows.clear();
    hd::forward_kinematics(hand, data);
    const int tip = hd::finger_body(1, 2);
    const Vec3 point = hd::body_point(data, tip, Vec3(0.018, 0.0, 0.0));
    hd::add_contact(rows, {.hand = 0, .a = tip}, hand, data, {tip, point, Vec3::UnitZ()}, 0.5);
    // A finger closing fast on its extension limit: a limit row as well.
    data.q[hd::finger_body(2, 1)] = 0.001;
    data.qd[hd::finger_body(2, 1)] = -5.0;
    const hd::StepReport report = hd::step(
        hand, data, hd::pd_torques(gains, data, target, JointVector::Zero()), rows, settings);
    ASSERT_GE(report.constraint_rows, 4);
  }
  EXPECT_EQ(allocation_count() - before, 0);
}

}  // namespace
