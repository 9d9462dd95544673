#include "delassus.h"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace lifeline::hand_dynamics {
namespace {

// Two unit tangents completing the unit normal to a right-handed frame. Crossing with the
// coordinate axis least aligned with the normal keeps the first tangent well away from zero
// length whatever the normal.
void tangent_basis(const Vec3& normal, Vec3& t1, Vec3& t2) {
  int least = 0;
  normal.cwiseAbs().minCoeff(&least);
  t1 = normal.cross(Vec3::Unit(least)).normalized();
  t2 = normal.cross(t1);
}

int add_row(ConstraintRows& rows, const JointVector& jacobian_row, const ConstraintInfo& info) {
  const int i = rows.count++;
  rows.jacobian.row(i) = jacobian_row.transpose();
  rows.info[i] = info;
  rows.impulse.conservativeResize(rows.count);
  rows.impulse[i] = 0.0;
  return i;
}

}  // namespace

int add_contact(const HandModel& model, const HandData& data, ConstraintRows& rows, int body,
                const Vec3& point, const Vec3& normal, double mu, double normal_bias) {
  if (rows.full(3)) return -1;
  Vec3 t1, t2;
  tangent_basis(normal, t1, t2);
  const int normal_row = add_row(rows, point_jacobian_row(model, data, body, point, normal),
                                 {ConstraintKind::contact_normal, body, normal_bias});
  // Box friction inscribed in the cone: mu / sqrt 2 on each tangent.
  const ConstraintInfo friction{ConstraintKind::contact_friction, body, 0.0, normal_row,
                                mu / std::numbers::sqrt2};
  add_row(rows, point_jacobian_row(model, data, body, point, t1), friction);
  add_row(rows, point_jacobian_row(model, data, body, point, t2), friction);
  return normal_row;
}

int add_joint_limit(ConstraintRows& rows, int joint, ConstraintKind side, double bias) {
  if (rows.full(1)) return -1;
  JointVector row = JointVector::Zero();
  row[joint] = side == ConstraintKind::joint_lower_limit ? 1.0 : -1.0;
  return add_row(rows, row, {side, joint, bias});
}

JointVector inverse_mass_times(const HandModel& model, const HandData& data,
                               const JointVector& generalized_force) {
  // The test force enters like a joint torque in ABA's second and third passes, with every
  // velocity term zero, so only U_i, d_i and the transforms of the last ABA are needed.
  // A contact row's force is non-zero only on the body's ancestors, so on the way to the root
  // only the bodies it has reached (bit i of loaded) do any work.
  std::array<Vec6, kDof> bias;
  std::uint32_t loaded = 0;
  JointVector u;
  for (int i = kDof - 1; i >= 0; --i) {
    const bool reached = (loaded >> i) & 1u;
    if (!reached && generalized_force[i] == 0.0) {
      u[i] = 0.0;
      continue;
    }
    if (!reached) bias[i].setZero();
    u[i] = generalized_force[i] - model.motion_subspace(i).dot(bias[i]);
    const int parent = model.parent(i);
    if (parent == kTorso) continue;
    const Vec6 transmitted = data.parent_to_body[i].transpose_force(
        bias[i] + (data.inverse_joint_inertia[i] * u[i]) * data.inertia_times_axis[i]);
    if ((loaded >> parent) & 1u) {
      bias[parent] += transmitted;
    } else {
      bias[parent] = transmitted;
      loaded |= 1u << parent;
    }
  }
  std::array<Vec6, kDof> acceleration;
  JointVector qdd;
  for (int i = 0; i < kDof; ++i) {
    const int parent = model.parent(i);
    const Vec6 a =
        parent == kTorso ? Vec6::Zero() : data.parent_to_body[i].apply_motion(acceleration[parent]);
    qdd[i] = data.inverse_joint_inertia[i] * (u[i] - data.inertia_times_axis[i].dot(a));
    acceleration[i] = a + model.motion_subspace(i) * qdd[i];
  }
  return qdd;
}

void assemble_delassus(const HandModel& model, const HandData& data,
                       const JointVector& free_velocity, ConstraintRows& rows) {
  const int m = rows.count;
  MixedLcp& lcp = rows.problem;
  lcp.resize(m);
  for (int i = 0; i < m; ++i) {
    const ConstraintInfo& info = rows.info[i];
    if (info.kind == ConstraintKind::contact_friction) {
      lcp.bounds[i].friction_normal = info.normal_row;
      lcp.bounds[i].friction_coefficient = info.friction_coefficient;
    }
    // (4): b_i = J_i qd' + bias_i, the row's velocity without constraint impulses.
    lcp.b[i] = rows.jacobian.row(i).dot(free_velocity) + info.bias;
    rows.response.col(i) = inverse_mass_times(model, data, rows.jacobian.row(i).transpose());
  }
  // A is symmetric: each entry once, J_i . (M^-1 J_j^T).
  for (int i = 0; i < m; ++i) {
    for (int j = i; j < m; ++j) {
      lcp.A(i, j) = lcp.A(j, i) = rows.jacobian.row(i).dot(rows.response.col(j));
    }
  }
}

}  // namespace lifeline::hand_dynamics
