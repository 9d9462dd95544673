#include "articulated_body.h"

namespace lifeline::hand_dynamics {

void forward_dynamics(const HandModel& model, HandData& data, const JointVector& tau,
                      const Vec3& gravity) {
  forward_kinematics(model, data);

  // Pass 1, root to leaves: body velocities, velocity-product accelerations c_i and the
  // rigid-body bias forces v x* I v.
  for (int i = 0; i < kDof; ++i) {
    const int parent = model.parent(i);
    const Vec6 joint_velocity = model.motion_subspace(i) * data.qd[i];
    data.velocity[i] =
        parent == kTorso
            ? joint_velocity
            : Vec6(data.parent_to_body[i].apply_motion(data.velocity[parent]) + joint_velocity);
    data.velocity_product[i] = cross_motion(data.velocity[i], joint_velocity);
    data.articulated_inertia[i] = model.spatial_inertia(i);
    data.articulated_bias[i] =
        cross_force(data.velocity[i], model.spatial_inertia(i) * data.velocity[i]);
  }

  // Pass 2, leaves to root: articulated inertias and bias forces, each body handing its parent
  // what it transmits through its joint.
  for (int i = kDof - 1; i >= 0; --i) {
    const Vec6& s = model.motion_subspace(i);
    const Mat6& inertia = data.articulated_inertia[i];
    const Vec6 u_axis = inertia * s;
    const double d = s.dot(u_axis) + model.body(i).armature + data.implicit_diagonal[i];
    const double d_inv = 1.0 / d;
    const double u = tau[i] - s.dot(data.articulated_bias[i]);
    data.inertia_times_axis[i] = u_axis;
    data.inverse_joint_inertia[i] = d_inv;
    data.joint_force_residual[i] = u;
    const int parent = model.parent(i);
    if (parent == kTorso) continue;
    const Mat6 transmitted_inertia = inertia - d_inv * u_axis * u_axis.transpose();
    const Vec6 transmitted_bias = data.articulated_bias[i] +
                                  transmitted_inertia * data.velocity_product[i] +
                                  (d_inv * u) * u_axis;
    const SpatialTransform& x = data.parent_to_body[i];
    data.articulated_inertia[parent] += transpose_inertia(x, transmitted_inertia);
    data.articulated_bias[parent] += x.transpose_force(transmitted_bias);
  }

  // Pass 3, root to leaves: joint and body accelerations. Gravity is the torso accelerating
  // upward: a_0 = -gravity.
  const Vec6 base_acceleration = spatial(Vec3::Zero(), -gravity);
  for (int i = 0; i < kDof; ++i) {
    const int parent = model.parent(i);
    const Vec6 a = data.parent_to_body[i].apply_motion(
                       parent == kTorso ? base_acceleration : data.acceleration[parent]) +
                   data.velocity_product[i];
    data.qdd[i] = data.inverse_joint_inertia[i] *
                  (data.joint_force_residual[i] - data.inertia_times_axis[i].dot(a));
    data.acceleration[i] = a + model.motion_subspace(i) * data.qdd[i];
  }
}

}  // namespace lifeline::hand_dynamics
