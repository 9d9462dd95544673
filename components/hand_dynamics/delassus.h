// The constraint rows J of (1) and the mixed LCP (4) they give: A = J M^-1 J^T (the Delassus
// matrix) and b = J qd' + bias, with lambda the constraint impulses (N s, N m s) over one step.
// M^-1 J^T is computed column by column by test-force propagation (the extended articulated-
// body method, the paper's [17]; Kokkevis, Mirtich): reusing the articulated inertias of the
// last forward_dynamics, each column costs O(n), and M is never formed or inverted.
#pragma once

#include <array>

#include "hand_data.h"
#include "projected_gauss_seidel.h"

namespace lifeline::hand_dynamics {

enum class ConstraintKind {
  contact_normal,
  contact_friction,
  joint_lower_limit,
  joint_upper_limit
};

struct ConstraintInfo {
  ConstraintKind kind = ConstraintKind::contact_normal;
  int body = 0;       // the body touched, or the joint limited
  double bias = 0.0;  // added to b_i (m/s, rad/s)
  // Friction rows: the contact's normal row and the box bound factor mu_row of (4).
  int normal_row = -1;
  double friction_coefficient = 0.0;
};

// Fixed capacity: adding rows and assembling allocate nothing.
struct ConstraintRows {
  int count = 0;
  Eigen::Matrix<double, kMaxConstraintRows, kDof, Eigen::RowMajor> jacobian;  // J, count rows
  Eigen::Matrix<double, kDof, kMaxConstraintRows> response;  // M^-1 J^T, count columns
  std::array<ConstraintInfo, kMaxConstraintRows> info;
  MixedLcp problem;  // (4), filled by assemble_delassus
  // lambda, one per row: zero when a row is added; set it to warm-start the solver, which
  // leaves its result here.
  ConstraintVector impulse;

  void clear() {
    count = 0;
    impulse.resize(0);
  }
  bool full(int more) const { return count + more > kMaxConstraintRows; }
};

// A contact of `body` at `point` (CCS, on the body) with an obstacle whose unit outward normal
// is `normal` (CCS): a non-negative impulse pushes the body along +normal. Adds the normal row
// (bias normal_bias, e.g. -erp depth / dt to push out a penetration, or gap / dt for a contact
// not yet closed) and two friction rows along an orthonormal tangent pair. Friction is a box
// inscribed in the Coulomb cone: each tangent row is bounded by +-(mu / sqrt 2) lambda_n, so
// the total friction never exceeds mu lambda_n (up to 29 % less than the cone along the
// tangent axes). Needs forward_kinematics; returns the normal row's index, -1 when full.
int add_contact(const HandModel& model, const HandData& data, ConstraintRows& rows, int body,
                const Vec3& point, const Vec3& normal, double mu, double normal_bias = 0.0);

// A one-sided limit of joint `joint`: a non-negative impulse pushes q up at the lower limit
// (row +e_joint) and down at the upper one (row -e_joint). Returns the row, -1 when full.
int add_joint_limit(ConstraintRows& rows, int joint, ConstraintKind side, double bias);

// M(q)^-1 Q for a generalized force Q, by test-force propagation through the articulated
// inertias of the last forward_dynamics (with zero velocities and gravity): a pass to the root
// with u_i = Q_i - S_i^T p_i and p_parent += X^T (p_i + U_i u_i / d_i), then the acceleration
// pass qdd_i = (u_i - U_i^T a_i) / d_i. O(n); allocates nothing.
JointVector inverse_mass_times(const HandModel& model, const HandData& data,
                               const JointVector& generalized_force);

// Fills rows.response (M^-1 J_i^T for each row, by inverse_mass_times) and rows.problem (A, b
// and the bounds: normals and limits [0, inf), friction rows tied to their normal).
// free_velocity is qd' of (3). Needs forward_dynamics at the same q. Allocates nothing.
void assemble_delassus(const HandModel& model, const HandData& data,
                       const JointVector& free_velocity, ConstraintRows& rows);

}  // namespace lifeline::hand_dynamics
