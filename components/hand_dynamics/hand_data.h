// The hand as hand_dynamics works on it: world's tree and kinematics (world/hand.h,
// world/kinematics.h), and the data the dynamics stages write (MuJoCo's mjData), HandData.
#pragma once

#include <array>

#include "spatial.h"
#include "world/hand.h"
#include "world/kinematics.h"

namespace lifeline::hand_dynamics {

using world::Body;
using world::body_origin;
using world::body_point;
using world::body_rotation;
using world::build_hand;
using world::eva_glove_hand;
using world::finger_body;
using world::FingerParameters;
using world::forward_kinematics;
using world::hand_capsules;
using world::HandCapsule;
using world::HandModel;
using world::HandParameters;
using world::joint_transform;
using world::JointMatrix;
using world::JointType;
using world::JointVector;
using world::kBaseDof;
using world::kDof;
using world::kFingerCount;
using world::kFingerDof;
using world::kHandCapsules;
using world::kNoLimit;
using world::kPalm;
using world::kPhalangesPerFinger;
using world::kTorso;
using world::make_hand;
using world::neutral_pose;
using world::PhalanxParameters;
using world::point_jacobian_row;
using world::point_velocity;
using world::Side;

// Everything the dynamics stages write for one hand: the kinematics, and the articulated-body
// algorithm's workspace. All fixed-size: nothing here allocates, so a step that only touches
// HandData allocates nothing.
struct HandData : world::HandKinematics {
  JointVector qdd = JointVector::Zero();  // m/s^2, rad/s^2: the last forward_dynamics

  // forward_dynamics (the articulated-body algorithm), all in body coordinates
  std::array<Vec6, kDof> velocity;                 // v_i
  std::array<Vec6, kDof> velocity_product;         // c_i = crm(v_i) S_i qd_i
  std::array<Vec6, kDof> articulated_bias;         // pA_i
  std::array<Mat6, kDof> articulated_inertia;      // IA_i
  std::array<Vec6, kDof> inertia_times_axis;       // U_i = IA_i S_i
  std::array<double, kDof> inverse_joint_inertia;  // 1 / d_i, d_i = S_i^T U_i + armature_i
  // Added to d_i like the armature: dt kd + dt^2 kp of an implicit PD (scene.h), so that ABA
  // and the Delassus matrix use M + dt D + dt^2 K. Zero for the plain explicit scheme.
  JointVector implicit_diagonal = JointVector::Zero();
  std::array<double, kDof> joint_force_residual;  // u_i = tau_i - S_i^T pA_i
  std::array<Vec6, kDof> acceleration;            // a_i
};

}  // namespace lifeline::hand_dynamics
