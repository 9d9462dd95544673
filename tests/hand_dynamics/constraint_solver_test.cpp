// hand_dynamics: the Delassus matrix of (4) by test-force propagation against J M^-1 J^T formed
// densely (M from CRBA, J from the analytic point Jacobian, itself checked against central
// differences in hand_model_test); PGS for (4) against the LCP conditions and against Lemke's
// direct method; box friction inside the Coulomb cone; warm starting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "articulated_body.h"
#include "crba.h"
#include "delassus.h"
#include "hand_data.h"
#include "lemke.h"
#include "projected_gauss_seidel.h"
#include "random_hand.h"

namespace hd = lifeline::hand_dynamics;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using hd::JointMatrix;
using hd::JointVector;
using hd::Side;
using hd::Vec3;
using lifeline::world::testing::random_configuration;
using lifeline::world::testing::random_unit;

namespace {

constexpr double kPi = std::numbers::pi;

// A hand in a random pose, after forward_dynamics (the factorisation the Delassus pass reuses),
// touching at `contacts` points spread over palm and phalanges, with random normals, plus the
// limit rows of two joints.
struct Scene {
  hd::HandModel hand = hd::make_hand(Side::right);
  hd::HandData data;
  hd::ConstraintRows rows;
  JointVector free_velocity;
  hd::Velocities free;  // free_velocity as hand 0's

  Scene(std::mt19937& rng, int contacts, double phi = std::nan("")) {
    data.q = random_configuration(hand, rng);
    if (!std::isnan(phi)) data.q[4] = phi;
    hd::forward_dynamics(hand, data, JointVector::Zero());
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int c = 0; c < contacts; ++c) {
      const int body = c == 0 ? hd::kPalm : hd::kBaseDof + (7 * c) % hd::kFingerDof;
      const Vec3 point = hd::body_point(data, body, Vec3(0.01, 0.3 * u(rng) * 0.01, 0.008));
      hd::add_contact(rows, {.hand = 0, .a = body}, hand, data, {body, point, random_unit(rng)},
                      0.6);
    }
    hd::add_joint_limit(rows, 0, hd::finger_body(1, 1), hd::ConstraintKind::joint_lower_limit, 0.0);
    hd::add_joint_limit(rows, 0, hd::finger_body(3, 0), hd::ConstraintKind::joint_upper_limit, 0.0);
    for (int i = 0; i < hd::kDof; ++i) free_velocity[i] = (i < 3 ? 0.2 : 1.0) * u(rng);
    free.hands[0] = free_velocity;
    assemble();
  }

  void assemble() { hd::assemble_delassus({&hand, 1}, {&data, 1}, free, rows); }
};

MatrixXd dense_delassus(const Scene& s) {
  const JointMatrix m = hd::mass_matrix(s.hand, s.data.q);
  const MatrixXd j = s.rows.jacobian.topRows(s.rows.count);
  return j * m.ldlt().solve(j.transpose());
}

TEST(Delassus, InverseMassTimesMatchesCrba) {
  std::mt19937 rng(21);
  const hd::HandModel hand = hd::make_hand(Side::left);
  hd::HandData data;
  for (int trial = 0; trial < 20; ++trial) {
    data.q = random_configuration(hand, rng);
    data.qd = JointVector::Random();
    hd::forward_dynamics(hand, data, JointVector::Random(), Vec3(0, 0, 9.81));
    const JointVector force = JointVector::Random();
    const JointVector response = hd::inverse_mass_times(hand, data, force);
    // Residual of M x = Q, which does not depend on how well a dense solve does.
    EXPECT_LT((hd::mass_matrix(hand, data.q) * response - force).norm(), 1e-12 * force.norm());
  }
}

TEST(Delassus, ColumnsMatchDenseJMinvJt) {
  std::mt19937 rng(22);
  for (int trial = 0; trial < 10; ++trial) {
    const Scene s(rng, 1 + trial % 5);
    const int m = s.rows.count;
    const MatrixXd expected = dense_delassus(s);
    const MatrixXd a = s.rows.problem.A;
    ASSERT_EQ(a.rows(), m);
    EXPECT_LT((a - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff());
    EXPECT_EQ((a - a.transpose()).cwiseAbs().maxCoeff(), 0.0);
    // b = J qd' + bias.
    const VectorXd b = s.rows.jacobian.topRows(m) * s.free_velocity;
    EXPECT_LT((s.rows.problem.b - b).cwiseAbs().maxCoeff(), 1e-14 * b.cwiseAbs().maxCoeff());
    // Each response column solves M x = J_i^T.
    const JointMatrix mass = hd::mass_matrix(s.hand, s.data.q);
    for (int i = 0; i < m; ++i) {
      const JointVector jt = s.rows.jacobian.row(i).transpose();
      EXPECT_LT((mass * s.rows.response.col(i) - jt).norm(), 1e-12 * jt.norm());
    }
  }
}

// 16 contacts (48 rows) on 21 degrees of freedom: A has rank at most 21 and must still be
// positive semi-definite.
TEST(Delassus, PositiveSemiDefiniteWithMoreRowsThanDof) {
  std::mt19937 rng(23);
  const Scene s(rng, 16);
  ASSERT_EQ(s.rows.count, 50);
  const MatrixXd a = s.rows.problem.A;
  const VectorXd eigen = Eigen::SelfAdjointEigenSolver<MatrixXd>(a).eigenvalues();
  EXPECT_GE(eigen.minCoeff(), -1e-12 * eigen.maxCoeff());
  EXPECT_LT(eigen[a.rows() - hd::kDof - 1], 1e-10 * eigen.maxCoeff());  // the null space
  EXPECT_LT((a - dense_delassus(s)).cwiseAbs().maxCoeff(), 1e-10 * a.cwiseAbs().maxCoeff());
}

TEST(Delassus, FiniteAtTheGimbalLock) {
  std::mt19937 rng(24);
  for (double phi : {kPi / 2, -kPi / 2}) {
    const Scene s(rng, 4, phi);
    const MatrixXd a = s.rows.problem.A;
    ASSERT_TRUE(a.allFinite());
    EXPECT_LT((a - dense_delassus(s)).cwiseAbs().maxCoeff(), 1e-10 * a.cwiseAbs().maxCoeff());
  }
}

TEST(Delassus, ContactRowsAreNormalAndOrthonormalTangents) {
  std::mt19937 rng(25);
  const hd::HandModel hand = hd::make_hand(Side::right);
  hd::HandData data;
  data.q = random_configuration(hand, rng);
  hd::forward_kinematics(hand, data);
  data.qd = JointVector::Random();
  for (Vec3 normal :
       {Vec3(Vec3::UnitX()), Vec3(-1e-300, 0, 1), random_unit(rng), random_unit(rng)}) {
    normal.normalize();
    hd::ConstraintRows rows;
    const int body = hd::finger_body(2, 2);
    const Vec3 point = hd::body_point(data, body, Vec3(0.02, 0, 0));
    ASSERT_EQ(hd::add_contact(rows, {.hand = 0, .a = body}, hand, data,
                              {body, point, normal, -0.01}, 0.8),
              0);
    ASSERT_EQ(rows.count, 3);
    // Rows are the velocity of the point along n, t1, t2: recover the velocity from them.
    const Vec3 v = hd::point_velocity(hand, data, body, point);
    Vec3 along;
    for (int i = 0; i < 3; ++i) along[i] = rows.jacobian.row(i).dot(data.qd);
    EXPECT_NEAR(along[0], normal.dot(v), 1e-14);
    EXPECT_NEAR(along.norm(), v.norm(), 1e-14);  // an orthonormal frame keeps the length
    EXPECT_EQ(rows.key[0].kind, hd::ConstraintKind::contact_normal);
    EXPECT_EQ(rows.bias[0], -0.01);
    EXPECT_EQ(rows.problem.bounds[1].friction_normal, 0);
    EXPECT_DOUBLE_EQ(rows.problem.bounds[2].friction_coefficient, 0.8 / std::numbers::sqrt2);
  }
}

// --- Lemke ---------------------------------------------------------------------------------

TEST(Lemke, SolvesSmallLcpsByHand) {
  MatrixXd m(2, 2);
  m << 2, 1, 1, 2;
  // Both unknowns active: 2 z1 + z2 = 5, z1 + 2 z2 = 6.
  hd::LemkeResult r = hd::lemke(m, VectorXd(Eigen::Vector2d(-5, -6)));
  ASSERT_TRUE(r.solved);
  EXPECT_NEAR(r.z[0], 4.0 / 3.0, 1e-14);
  EXPECT_NEAR(r.z[1], 7.0 / 3.0, 1e-14);
  // One active: z = (1/2, 0), w = (0, 3.5).
  r = hd::lemke(m, VectorXd(Eigen::Vector2d(-1, 3)));
  ASSERT_TRUE(r.solved);
  EXPECT_NEAR(r.z[0], 0.5, 1e-15);
  EXPECT_EQ(r.z[1], 0.0);
  // q >= 0: z = 0.
  r = hd::lemke(m, VectorXd(Eigen::Vector2d(1, 0)));
  EXPECT_TRUE(r.solved && r.z.isZero());
  // Infeasible (w = -z - 1 can never be >= 0): a ray, not a wrong answer.
  EXPECT_FALSE(hd::lemke(MatrixXd::Constant(1, 1, -1.0), VectorXd::Constant(1, -1.0)).solved);
}

// --- PGS -----------------------------------------------------------------------------------

// A random symmetric matrix B B^T + shift I of size n (rank r when shift = 0 and r < n).
MatrixXd random_psd(std::mt19937& rng, int n, int r, double shift) {
  std::normal_distribution<double> g(0.0, 1.0);
  MatrixXd b(n, r);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < r; ++j) b(i, j) = g(rng);
  }
  return b * b.transpose() / r + shift * MatrixXd::Identity(n, n);
}

hd::MixedLcp unilateral_problem(const MatrixXd& a, const VectorXd& b) {
  hd::MixedLcp lcp;
  lcp.resize(static_cast<int>(b.size()));
  lcp.A = a;
  lcp.b = b;
  return lcp;
}

void expect_lcp_solution(const hd::MixedLcp& lcp, const hd::ConstraintVector& lambda,
                         double tolerance) {
  const VectorXd w = lcp.A * lambda + lcp.b;
  for (int i = 0; i < lcp.size(); ++i) {
    double lower, upper;
    hd::row_bounds(lcp, lambda, i, lower, upper);
    EXPECT_GE(lambda[i], lower - tolerance) << i;
    EXPECT_LE(lambda[i], upper + tolerance) << i;
    if (upper - lower <= tolerance) {
      continue;  // a friction row without normal impulse: lambda = 0, any w
    }
    if (lambda[i] > lower + tolerance && lambda[i] < upper - tolerance) {
      EXPECT_NEAR(w[i], 0.0, tolerance) << i;  // strictly inside: w = 0
    } else if (lambda[i] <= lower + tolerance) {
      EXPECT_GE(w[i], -tolerance) << i;  // at the lower bound: w >= 0
    } else {
      EXPECT_LE(w[i], tolerance) << i;  // at the upper bound: w <= 0
    }
    if (lcp.bounds[i].friction_normal < 0 && lcp.bounds[i].upper == hd::kUnbounded &&
        lcp.bounds[i].lower == 0.0) {
      EXPECT_NEAR(lambda[i] * w[i], 0.0, tolerance * std::max(1.0, std::abs(lambda[i])));
    }
  }
}

TEST(ProjectedGaussSeidel, AgreesWithLemkeOnPositiveDefiniteProblems) {
  std::mt19937 rng(31);
  std::normal_distribution<double> g(0.0, 1.0);
  hd::PgsSettings settings;
  settings.tolerance = 1e-12;
  settings.max_sweeps = 5000;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 11;  // 2 .. 12 unknowns
    const MatrixXd a = random_psd(rng, n, n, 0.1);
    VectorXd b(n);
    for (double& x : b) x = g(rng);
    const hd::MixedLcp lcp = unilateral_problem(a, b);
    hd::ConstraintVector lambda;
    const hd::PgsResult result = hd::projected_gauss_seidel(lcp, lambda, settings);
    ASSERT_TRUE(result.converged) << trial << " residual " << result.residual;
    EXPECT_LE(result.residual, 1e-12);
    expect_lcp_solution(lcp, lambda, 1e-10);
    const hd::LemkeResult direct = hd::lemke(a, b);
    ASSERT_TRUE(direct.solved);
    EXPECT_LT((VectorXd(lambda) - direct.z).cwiseAbs().maxCoeff(), 1e-9) << trial;
  }
}

// Positive semi-definite and rank-deficient, as the hand's A with many contacts: lambda need
// not be unique, but w is, and PGS must reach a solution of the LCP.
TEST(ProjectedGaussSeidel, SolvesSemiDefiniteProblems) {
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  hd::PgsSettings settings;
  settings.tolerance = 1e-9;
  settings.max_sweeps = 20000;
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 12;
    const MatrixXd a = random_psd(rng, n, 5, 0.0);
    // A solvable problem: pick the solution, complementary lambda* and w*, then b.
    VectorXd lambda_star(n), w_star(n);
    for (int i = 0; i < n; ++i) {
      const bool active = u(rng) < 0.5;
      lambda_star[i] = active ? u(rng) : 0.0;
      w_star[i] = active ? 0.0 : u(rng);
    }
    const VectorXd b = w_star - a * lambda_star;
    const hd::MixedLcp lcp = unilateral_problem(a, b);
    hd::ConstraintVector lambda;
    const hd::PgsResult result = hd::projected_gauss_seidel(lcp, lambda, settings);
    ASSERT_TRUE(result.converged) << trial << " residual " << result.residual;
    expect_lcp_solution(lcp, lambda, 1e-7);
    EXPECT_LT((a * VectorXd(lambda) + b - w_star).cwiseAbs().maxCoeff(), 1e-6);
  }
}

// Box friction, bounds +-mu_row lambda_n, written as a standard LCP for Lemke: each tangent
// row t splits into lambda_t = l+ - l- and gets a slack s with
//   0 <= l+ _|_ w_t + s >= 0,   0 <= l- _|_ -w_t + s >= 0,   0 <= s _|_ mu lambda_n - l+ - l- >= 0.
// Contacts are (normal, t1, t2) triples in that order.
VectorXd lemke_box_friction(const MatrixXd& a, const VectorXd& b, double mu_row) {
  const int contacts = static_cast<int>(b.size()) / 3;
  const int n = 7 * contacts;  // per contact: lambda_n, and (l+, l-, s) for each tangent
  // Map from the LCP's unknowns z to lambda: lambda = P z.
  MatrixXd p = MatrixXd::Zero(b.size(), n);
  for (int c = 0; c < contacts; ++c) {
    p(3 * c, 7 * c) = 1.0;
    for (int t = 0; t < 2; ++t) {
      p(3 * c + 1 + t, 7 * c + 1 + 3 * t) = 1.0;
      p(3 * c + 1 + t, 7 * c + 2 + 3 * t) = -1.0;
    }
  }
  MatrixXd m = MatrixXd::Zero(n, n);
  VectorXd q = VectorXd::Zero(n);
  const MatrixXd ap = a * p;
  for (int c = 0; c < contacts; ++c) {
    m.row(7 * c) = ap.row(3 * c);
    q[7 * c] = b[3 * c];
    for (int t = 0; t < 2; ++t) {
      const int plus = 7 * c + 1 + 3 * t, minus = plus + 1, slack = plus + 2;
      m.row(plus) = ap.row(3 * c + 1 + t);
      m(plus, slack) += 1.0;
      q[plus] = b[3 * c + 1 + t];
      m.row(minus) = -ap.row(3 * c + 1 + t);
      m(minus, slack) += 1.0;
      q[minus] = -b[3 * c + 1 + t];
      m(slack, 7 * c) = mu_row;
      m(slack, plus) = -1.0;
      m(slack, minus) = -1.0;
    }
  }
  const hd::LemkeResult r = hd::lemke(m, q);
  EXPECT_TRUE(r.solved);
  return p * r.z;
}

hd::MixedLcp friction_problem(const MatrixXd& a, const VectorXd& b, double mu_row) {
  hd::MixedLcp lcp = unilateral_problem(a, b);
  for (int i = 0; i < lcp.size(); ++i) {
    if (i % 3 != 0) {
      lcp.bounds[i].friction_normal = i - i % 3;
      lcp.bounds[i].friction_coefficient = mu_row;
    }
  }
  return lcp;
}

TEST(ProjectedGaussSeidel, BoxFrictionAgreesWithLemke) {
  std::mt19937 rng(33);
  std::normal_distribution<double> g(0.0, 1.0);
  hd::PgsSettings settings;
  settings.tolerance = 1e-12;
  settings.max_sweeps = 5000;
  int sliding = 0, sticking = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int contacts = 1 + trial % 2;  // 3 or 6 unknowns (7 or 14 for Lemke)
    const int n = 3 * contacts;
    const MatrixXd a = random_psd(rng, n, n, 0.2);
    VectorXd b(n);
    for (double& x : b) x = g(rng);
    for (int c = 0; c < contacts; ++c) b[3 * c] = -std::abs(b[3 * c]) - 0.2;  // approaching
    const double mu_row = 0.5 / std::numbers::sqrt2;
    const hd::MixedLcp lcp = friction_problem(a, b, mu_row);
    hd::ConstraintVector lambda;
    const hd::PgsResult result = hd::projected_gauss_seidel(lcp, lambda, settings);
    ASSERT_TRUE(result.converged) << trial;
    expect_lcp_solution(lcp, lambda, 1e-10);
    const VectorXd direct = lemke_box_friction(a, b, mu_row);
    EXPECT_LT((VectorXd(lambda) - direct).cwiseAbs().maxCoeff(), 1e-9) << trial;
    for (int c = 0; c < contacts; ++c) {
      const double limit = mu_row * lambda[3 * c];
      const bool at_bound = std::abs(std::abs(lambda[3 * c + 1]) - limit) < 1e-9 ||
                            std::abs(std::abs(lambda[3 * c + 2]) - limit) < 1e-9;
      ++(at_bound ? sliding : sticking);
    }
  }
  // Both regimes were exercised.
  EXPECT_GE(sliding, 3);
  EXPECT_GE(sticking, 3);
}

// The hand's own problems: contacts with mu = 0.6 and two limits. The friction impulse never
// leaves the Coulomb cone |lambda_t| <= mu lambda_n (the box is inscribed), and the solution
// satisfies (4) to the tolerance.
TEST(ProjectedGaussSeidel, HandContactsStayInsideTheFrictionCone) {
  std::mt19937 rng(34);
  hd::PgsSettings settings;
  settings.tolerance = 1e-9;
  settings.max_sweeps = 20000;
  for (int trial = 0; trial < 10; ++trial) {
    Scene s(rng, 2 + trial % 4);
    for (int i = 0; i < s.rows.count; ++i) {
      if (s.rows.key[i].kind == hd::ConstraintKind::contact_normal) {
        s.rows.problem.b[i] = -std::abs(s.rows.problem.b[i]);  // every contact closing
      }
    }
    const hd::PgsResult result =
        hd::projected_gauss_seidel(s.rows.problem, s.rows.impulse, settings);
    ASSERT_TRUE(result.converged) << trial << " residual " << result.residual;
    EXPECT_LE(result.residual, settings.tolerance);
    expect_lcp_solution(s.rows.problem, s.rows.impulse, 1e-8);
    for (int i = 0; i < s.rows.count; ++i) {
      if (s.rows.key[i].kind != hd::ConstraintKind::contact_normal) continue;
      const double normal = s.rows.impulse[i];
      const double tangential = s.rows.impulse.segment<2>(i + 1).norm();
      EXPECT_LE(tangential, 0.6 * normal + 1e-12) << trial << " row " << i;
    }
  }
}

// Hand problems of up to 12 unknowns (three contacts and two limits, minus one contact) solved
// again by Lemke: the same impulses.
TEST(ProjectedGaussSeidel, HandProblemsAgreeWithLemke) {
  std::mt19937 rng(35);
  hd::PgsSettings settings;
  settings.tolerance = 1e-12;
  settings.max_sweeps = 20000;
  for (int trial = 0; trial < 6; ++trial) {
    const int contacts = 1 + trial % 3;  // 3, 6 or 9 contact rows
    Scene s(rng, contacts);
    const int m = 3 * contacts;  // drop the limit rows: Lemke gets the contacts' box-friction LCP
    s.rows.count = m;
    s.assemble();
    for (int c = 0; c < contacts; ++c) s.rows.problem.b[3 * c] = -0.1 - 0.1 * c;
    hd::ConstraintVector lambda;
    const hd::PgsResult result = hd::projected_gauss_seidel(s.rows.problem, lambda, settings);
    ASSERT_TRUE(result.converged) << trial << " residual " << result.residual;
    const MatrixXd a = s.rows.problem.A;
    const VectorXd direct = lemke_box_friction(a, s.rows.problem.b, 0.6 / std::numbers::sqrt2);
    EXPECT_LT((VectorXd(lambda) - direct).cwiseAbs().maxCoeff(),
              1e-7 * direct.cwiseAbs().maxCoeff())
        << trial;
  }
}

TEST(ProjectedGaussSeidel, WarmStartReducesSweeps) {
  std::mt19937 rng(36);
  std::normal_distribution<double> g(0.0, 1.0);
  hd::PgsSettings settings;
  settings.tolerance = 1e-10;
  settings.max_sweeps = 20000;
  for (int trial = 0; trial < 5; ++trial) {
    Scene s(rng, 4);
    for (int i = 0; i < s.rows.count; ++i) {
      if (s.rows.key[i].kind == hd::ConstraintKind::contact_normal) {
        s.rows.problem.b[i] = -std::abs(s.rows.problem.b[i]) - 0.05;
      }
    }
    hd::ConstraintVector first;
    const hd::PgsResult cold = hd::projected_gauss_seidel(s.rows.problem, first, settings);
    ASSERT_TRUE(cold.converged);
    // The next step's problem: the same contacts, slightly different velocities.
    for (int i = 0; i < s.rows.count; ++i) s.rows.problem.b[i] += 1e-3 * g(rng);
    hd::ConstraintVector warm = first;
    hd::ConstraintVector again;
    const hd::PgsResult warm_result = hd::projected_gauss_seidel(s.rows.problem, warm, settings);
    const hd::PgsResult cold_result = hd::projected_gauss_seidel(s.rows.problem, again, settings);
    ASSERT_TRUE(warm_result.converged && cold_result.converged);
    EXPECT_LT(warm_result.sweeps, cold_result.sweeps) << trial;
    // Re-solving the solved problem takes no sweep at all.
    EXPECT_EQ(hd::projected_gauss_seidel(s.rows.problem, warm, settings).sweeps, 0);
  }
}

TEST(ProjectedGaussSeidel, ReportsAnUnconvergedSolve) {
  std::mt19937 rng(37);
  Scene s(rng, 5);
  hd::PgsSettings settings;
  settings.max_sweeps = 1;
  settings.tolerance = 1e-14;
  hd::ConstraintVector lambda;
  const hd::PgsResult result = hd::projected_gauss_seidel(s.rows.problem, lambda, settings);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.sweeps, 1);
  EXPECT_GT(result.residual, settings.tolerance);
  EXPECT_DOUBLE_EQ(result.residual, hd::complementarity_residual(s.rows.problem, lambda));
}

}  // namespace
