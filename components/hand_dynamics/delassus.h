// The constraint rows J of (1) and the mixed LCP (4) they give, for both hands and the panel's
// elements in one problem: A = J M^-1 J^T (the Delassus matrix) and b = J qd' + bias, with
// lambda the constraint impulses (N s, N m s) over one step. A row acts on one hand's
// coordinates, on the panel's, or on both (a finger on a moving element). M^-1 J^T of a hand
// row is computed column by column by test-force propagation (the extended articulated-body
// method, the paper's [17]; Kokkevis, Mirtich): reusing the articulated inertias of the last
// forward_dynamics, each column costs O(n), and M is never formed or inverted. The panel's M
// is diagonal.
//
// These are the pipeline's row stages: add_contact, add_joint_limits build rows,
// assemble_delassus forms (4), apply_impulses gives (5). The scene (scene.h) and the one-hand
// step (semi_implicit_euler.h) both run them.
#pragma once

#include <array>
#include <span>

#include "hand_data.h"
#include "projected_gauss_seidel.h"
#include "world/panel.h"

namespace lifeline::hand_dynamics {

using world::kPanelCoordinates;
using world::PanelVector;

enum class ConstraintKind {
  contact_normal,
  contact_friction,
  joint_lower_limit,
  joint_upper_limit,
  panel_lower_stop,
  panel_upper_stop
};

// What a row constrains. The same key in the next step is the same constraint, whose impulse
// warm-starts the solver there.
struct RowKey {
  ConstraintKind kind = ConstraintKind::contact_normal;
  int hand = 0;  // whose coordinates J is on: 0 (left, or a lone hand) or 1 (right); -1 none
  // Contact: the hand's capsule (or body), the panel shape touched, and 3 x the pair's point
  // + the direction (0 the normal, 1 and 2 the tangents). Limit: a is the joint. Stop: a is
  // the panel coordinate.
  int a = 0, b = 0, c = 0;
  bool operator==(const RowKey&) const = default;
};

// The velocities the rows act on: before the impulses, qd' of (3) for each hand and the panel's
// elements' free rates, with the elements' diagonal inertia (and the implicit terms of their
// springs and dampers); after apply_impulses, those of (5). A lone hand is hand 0, the panel at
// rest with unit inertia.
struct Velocities {
  std::array<JointVector, 2> hands;
  PanelVector panel = PanelVector::Zero();
  PanelVector panel_inertia = PanelVector::Ones();  // kg or kg m^2
};

// Fixed capacity: adding rows, assembling and applying allocate nothing.
struct ConstraintRows {
  int count = 0;
  std::array<RowKey, kMaxConstraintRows> key{};
  std::array<double, kMaxConstraintRows> bias{};  // added to b_i (m/s, rad/s)
  // J on the coordinates of the row's hand (zero for hand -1), and on the panel's.
  Eigen::Matrix<double, kMaxConstraintRows, kDof, Eigen::RowMajor> jacobian;
  Eigen::Matrix<double, kMaxConstraintRows, kPanelCoordinates, Eigen::RowMajor> panel_jacobian;
  Eigen::Matrix<double, kDof, kMaxConstraintRows> response;  // M^-1 J^T of the row's hand
  MixedLcp problem;  // (4): bounds set as rows are added, A and b by assemble_delassus
  // lambda, one per row: zero when a row is added; set it to warm-start the solver, which
  // leaves its result here.
  ConstraintVector impulse;

  void clear() {
    count = 0;
    impulse.resize(0);
  }
  bool full(int more) const { return count + more > kMaxConstraintRows; }
  // A row with zero Jacobians, bounds [0, inf) and a zero impulse. Check full() first.
  int add(const RowKey& key, double bias);
};

// Where a hand touches an obstacle.
struct HandContact {
  int body = 0;                 // the body touched
  Vec3 point = Vec3::Zero();    // CCS, on the body
  Vec3 normal = Vec3::UnitZ();  // CCS, unit, outward from the obstacle
  // The normal row's bias, e.g. -erp depth / dt to push out a penetration, or gap / dt for a
  // contact not yet closed.
  double bias = 0.0;
};

// How a point fixed to a moving obstacle moves with the panel's rates (3 x kPanelCoordinates).
using ObstacleJacobian = Eigen::Matrix<double, 3, kPanelCoordinates>;

// The rows of a contact of hand key.hand: a non-negative impulse pushes the body along
// +normal. The normal row, then two friction rows along an orthonormal tangent pair, keyed
// key.c + 0, 1, 2. Friction is a box inscribed in the Coulomb cone: each tangent row is
// bounded by +-(mu / sqrt 2) lambda_n, so the total friction never exceeds mu lambda_n (up to
// 29 % less than the cone along the tangent axes). With `obstacle`, the obstacle's point
// moves with the panel and the rows measure the velocity relative to it. Needs
// forward_kinematics; returns the normal row's index, -1 when full.
int add_contact(ConstraintRows& rows, const RowKey& key, const HandModel& model,
                const HandData& data, const HandContact& contact, double mu,
                const ObstacleJacobian* obstacle = nullptr);

// A one-sided limit of hand `hand`'s joint `joint`: a non-negative impulse pushes q up at the
// lower limit (row +e_joint) and down at the upper one (row -e_joint). Returns the row, -1
// when full.
int add_joint_limit(ConstraintRows& rows, int hand, int joint, ConstraintKind side, double bias);

// The bias of a one-sided limit row: an open gap allows the speed that closes it in one step
// (gap / dt), a violation (gap < 0) is pushed back by `correction` of it per step.
inline double limit_bias(double gap, double correction, double dt) {
  return (gap >= 0.0 ? gap : correction * gap) / dt;
}

// How the limit rows are chosen: a joint this close to a limit (rad; m) gets its row even if
// its free motion (3) stays clear, since contact impulses in the same solve may push it there
// (the row costs nothing when it is not needed: its impulse is then 0), and `correction` of a
// violation is removed per step.
struct LimitSettings {
  double margin = 0.02;
  double correction = 0.2;
  double dt = 1e-3;  // s
};

// The limit rows of hand `hand`'s joints within the margin of a limit or whose free motion
// (free_velocity, (3)) would pass one within the step; rows past kMaxConstraintRows are
// dropped.
void add_joint_limits(ConstraintRows& rows, int hand, const HandModel& model, const HandData& data,
                      const JointVector& free_velocity, const LimitSettings& settings);

// M(q)^-1 Q for a generalized force Q, by test-force propagation through the articulated
// inertias of the last forward_dynamics (with zero velocities and gravity): a pass to the root
// with u_i = Q_i - S_i^T p_i and p_parent += X^T (p_i + U_i u_i / d_i), then the acceleration
// pass qdd_i = (u_i - U_i^T a_i) / d_i. O(n); allocates nothing.
JointVector inverse_mass_times(const HandModel& model, const HandData& data,
                               const JointVector& generalized_force);

// Fills rows.response (M^-1 J_i^T of each hand row, by inverse_mass_times on the row's hand)
// and rows.problem's A and b: b_i = bias_i + J_i qd' over the panel and the row's hand, and
// A_ij the sum over the hand the two rows share and the panel's elements of J_i M^-1 J_j^T.
// models and hands are indexed by RowKey::hand; `free` holds qd' of (3). Needs
// forward_dynamics at the same q. Allocates nothing.
void assemble_delassus(std::span<const HandModel> models, std::span<const HandData> hands,
                       const Velocities& free, ConstraintRows& rows);

// (5): qd = qd' + M^-1 J^T lambda for each hand and the panel's elements, applied to v in
// place with rows.impulse. Allocates nothing.
void apply_impulses(const ConstraintRows& rows, Velocities& v);

}  // namespace lifeline::hand_dynamics
