// One step of the paper's scheme for a lone hand: PD torques (7), the unconstrained velocity
// (3), the mixed LCP (4) over the contacts the caller found and the joint limits about to be
// passed, the velocity correction (5) and the position update (6). The same pipeline stages
// as the scene's (delassus.h), with explicit torques and no panel: what the tests and the
// engine comparison (bench/hand_engines) step.
#pragma once

#include "delassus.h"
#include "hand_data.h"
#include "projected_gauss_seidel.h"

namespace lifeline::hand_dynamics {

// k_p and k_d of (7), per coordinate (N/m and N s/m for r_h, N m/rad and N m s/rad for the
// angles).
struct PdGains {
  JointVector stiffness = JointVector::Zero();
  JointVector damping = JointVector::Zero();
};

// Gains the paper's explicit scheme keeps stable at dt = 1 ms for this hand, about critically
// damped: 50 N/m, 10 N s/m on r_h (0.78 kg); 1 N m/rad, 0.08 N m s/rad on the wrist; per
// phalanx from proximal to distal 0.05, 0.02, 0.01 N m/rad and 2e-3, 5e-4, 2e-4 N m s/rad,
// within dt kd lambda_max(M^-1) < 2 (docs/sources.md §2). Too soft to press the panel: the
// scene (scene.h) treats its stronger gains implicitly instead.
PdGains explicit_gains();

// (7): Q_e = -k_p (q - q_d) - k_d (qd - qd_d).
JointVector pd_torques(const PdGains& gains, const HandData& data, const JointVector& q_desired,
                       const JointVector& qd_desired);

struct StepSettings {
  double dt = 1e-3;             // s
  Vec3 gravity = Vec3::Zero();  // m/s^2, CCS
  PgsSettings solver;
  bool joint_limits = true;
  // Fraction of a limit violation removed per step (Baumgarte-style position correction).
  double limit_correction = 0.2;
  // A joint this close to a limit (rad; m) gets its limit row even if its free motion (3)
  // stays clear: contact impulses in the same solve may push it there. The row costs nothing
  // when it is not needed (its impulse is then 0).
  double limit_margin = 0.02;
};

struct StepReport {
  int constraint_rows = 0;  // contacts' rows and the limit rows added here
  PgsResult solver;         // sweeps 0, residual 0 when there was nothing to solve
};

// Advances data by settings.dt under the generalized forces tau held over the step. rows holds
// the contacts found at data.q (add_contact on hand 0 after forward_kinematics, having cleared
// the last step's rows), with their impulses as a warm start; the limit rows of joints within
// limit_margin of a limit, or whose free motion would pass one, are appended (a row lets q
// reach the limit exactly and pushes a violation back by limit_correction per step; rows past
// kMaxConstraintRows are dropped, StepReport::constraint_rows counts those solved).
// After the step rows has the Jacobians, M^-1 J^T and impulses of this step. (5) is applied as
// the constraint impulse, qd = qd' + M^-1 J^T lambda, so the velocity terms are not counted a
// second time. Allocates nothing.
StepReport step(const HandModel& model, HandData& data, const JointVector& tau,
                ConstraintRows& rows, const StepSettings& settings);

}  // namespace lifeline::hand_dynamics
