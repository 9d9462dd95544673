#include "semi_implicit_euler.h"

#include "articulated_body.h"

namespace lifeline::hand_dynamics {

PdGains explicit_gains() {
  PdGains gains;
  gains.stiffness.head<3>().setConstant(50.0);
  gains.damping.head<3>().setConstant(10.0);
  gains.stiffness.segment<3>(3).setConstant(1.0);
  gains.damping.segment<3>(3).setConstant(0.08);
  for (int f = 0; f < kFingerCount; ++f) {
    const double kp[] = {0.05, 0.02, 0.01};
    const double kd[] = {2e-3, 5e-4, 2e-4};
    for (int k = 0; k < kPhalangesPerFinger; ++k) {
      gains.stiffness[finger_body(f, k)] = kp[k];
      gains.damping[finger_body(f, k)] = kd[k];
    }
  }
  return gains;
}

JointVector pd_torques(const PdGains& gains, const HandData& data, const JointVector& q_desired,
                       const JointVector& qd_desired) {
  return -gains.stiffness.cwiseProduct(data.q - q_desired) -
         gains.damping.cwiseProduct(data.qd - qd_desired);
}

StepReport step(const HandModel& model, HandData& data, const JointVector& tau,
                ConstraintRows& rows, const StepSettings& settings) {
  Velocities v;
  forward_dynamics(model, data, tau, settings.gravity);  // (2)
  v.hands[0] = data.qd + settings.dt * data.qdd;         // (3)
  if (settings.joint_limits)
    add_joint_limits(rows, 0, model, data, v.hands[0],
                     {settings.limit_margin, settings.limit_correction, settings.dt});

  StepReport report;
  report.constraint_rows = rows.count;
  if (rows.count > 0) {
    assemble_delassus({&model, 1}, {&data, 1}, v, rows);                                  // (4)
    report.solver = projected_gauss_seidel(rows.problem, rows.impulse, settings.solver);  // (4)
    apply_impulses(rows, v);                                                              // (5)
  } else {
    report.solver.converged = true;
  }
  data.qd = v.hands[0];
  data.q += settings.dt * data.qd;  // (6)
  return report;
}

}  // namespace lifeline::hand_dynamics
