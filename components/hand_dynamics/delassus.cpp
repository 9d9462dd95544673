#include "delassus.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace lifeline::hand_dynamics {
namespace {

// An orthonormal tangent pair for a unit normal (the same for the same normal, so friction
// impulses warm-start along the same directions).
void tangents(const Vec3& n, Vec3& t1, Vec3& t2) {
  const Vec3 helper = std::abs(n.x()) < 0.8 ? Vec3::UnitX() : Vec3::UnitY();
  t1 = n.cross(helper).normalized();
  t2 = n.cross(t1);
}

}  // namespace

int ConstraintRows::add(const RowKey& row_key, double row_bias) {
  const int r = count++;
  key[r] = row_key;
  jacobian.row(r).setZero();
  panel_jacobian.row(r).setZero();
  bias[r] = row_bias;
  problem.bounds[r] = RowBounds{};
  impulse.conservativeResize(count);
  impulse[r] = 0.0;
  return r;
}

int add_contact(ConstraintRows& rows, const RowKey& key, const HandModel& model,
                const HandData& data, const HandContact& contact, double mu,
                const ObstacleJacobian* obstacle) {
  if (rows.full(3)) return -1;
  Vec3 t1, t2;
  tangents(contact.normal, t1, t2);
  const Vec3 directions[3] = {contact.normal, t1, t2};
  const int normal = rows.count;
  for (int r = 0; r < 3; ++r) {
    RowKey row_key = key;
    row_key.kind = r == 0 ? ConstraintKind::contact_normal : ConstraintKind::contact_friction;
    row_key.c = key.c + r;
    const int row = rows.add(row_key, r == 0 ? contact.bias : 0.0);
    rows.jacobian.row(row) =
        point_jacobian_row(model, data, contact.body, contact.point, directions[r]).transpose();
    // The obstacle's point moves with the panel: relative velocity hand - obstacle.
    if (obstacle) rows.panel_jacobian.row(row) = -(directions[r].transpose() * *obstacle);
    if (r > 0) {
      // Box friction inscribed in the cone: |lambda_t| <= mu / sqrt 2 lambda_n.
      rows.problem.bounds[row].friction_normal = normal;
      rows.problem.bounds[row].friction_coefficient = mu / std::numbers::sqrt2;
    }
  }
  return normal;
}

int add_joint_limit(ConstraintRows& rows, int hand, int joint, ConstraintKind side, double bias) {
  if (rows.full(1)) return -1;
  const int row = rows.add({side, hand, joint, 0, 0}, bias);
  rows.jacobian(row, joint) = side == ConstraintKind::joint_lower_limit ? 1.0 : -1.0;
  return row;
}

void add_joint_limits(ConstraintRows& rows, int hand, const HandModel& model, const HandData& data,
                      const JointVector& free_velocity, const LimitSettings& s) {
  for (int j = 0; j < kDof && !rows.full(1); ++j) {
    const Body& b = model.body(j);
    const double q = data.q[j], ahead = q + s.dt * free_velocity[j];
    if (model.has_lower_limit(j) && std::min(q, ahead) < b.lower_limit + s.margin) {
      add_joint_limit(rows, hand, j, ConstraintKind::joint_lower_limit,
                      limit_bias(q - b.lower_limit, s.correction, s.dt));
    } else if (model.has_upper_limit(j) && std::max(q, ahead) > b.upper_limit - s.margin) {
      add_joint_limit(rows, hand, j, ConstraintKind::joint_upper_limit,
                      limit_bias(b.upper_limit - q, s.correction, s.dt));
    }
  }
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

void assemble_delassus(std::span<const HandModel> models, std::span<const HandData> hands,
                       const Velocities& free, ConstraintRows& rows) {
  const int n = rows.count;
  // The responses: M^-1 J^T per hand row by test forces; the panel's M is diagonal.
  for (int r = 0; r < n; ++r) {
    const int h = rows.key[r].hand;
    if (h >= 0)
      rows.response.col(r) =
          inverse_mass_times(models[h], hands[h], rows.jacobian.row(r).transpose());
  }
  // (4): b_i = J_i qd' + bias_i, the row's velocity without constraint impulses, and A, each
  // entry once (it is symmetric).
  MixedLcp& lcp = rows.problem;
  lcp.A.resize(n, n);
  lcp.b.resize(n);
  for (int i = 0; i < n; ++i) {
    const int hi = rows.key[i].hand;
    double b = rows.bias[i] + rows.panel_jacobian.row(i).dot(free.panel.transpose());
    if (hi >= 0) b += rows.jacobian.row(i).dot(free.hands[hi].transpose());
    lcp.b[i] = b;
    for (int j = i; j < n; ++j) {
      double a = 0.0;
      if (hi >= 0 && rows.key[j].hand == hi)
        a += rows.jacobian.row(i).dot(rows.response.col(j).transpose());
      for (int k = 0; k < kPanelCoordinates; ++k)
        a += rows.panel_jacobian(i, k) * rows.panel_jacobian(j, k) / free.panel_inertia[k];
      lcp.A(i, j) = lcp.A(j, i) = a;
    }
  }
}

void apply_impulses(const ConstraintRows& rows, Velocities& v) {
  for (int r = 0; r < rows.count; ++r) {
    const double lambda = rows.impulse[r];
    if (lambda == 0.0) continue;
    const int h = rows.key[r].hand;
    if (h >= 0) v.hands[h] += lambda * rows.response.col(r);
    for (int k = 0; k < kPanelCoordinates; ++k)
      v.panel[k] += lambda * rows.panel_jacobian(r, k) / v.panel_inertia[k];
  }
}

}  // namespace lifeline::hand_dynamics
