# Verification study: how far the fast body integrators drift from a tight reference.
#
# The tumble-arrest drill (scenarios/tumble_arrest.yaml) flown for 10 minutes at a 1 ms
# macro-step with four bodies side by side, all fed the same thrust and torque commands
# (one output of the hand controller feeding four inputs):
#   body_sie   the paper's semi-implicit Euler, one step per macro-step (1 ms);
#   body_rk4   classical RK4, one step per macro-step (1 ms);
#   reference  SUNDIALS CVODE at rtol 1e-10 (body_reference: the same equations (8), (9));
#   body_fine  RK4 at 50 us (20 steps per macro-step): a check on the reference itself.
# The controller flies on the reference's sensors, so all see identical inputs and the
# divergence is the integrators' error alone. The study writes divergence.csv and
# divergence.svg beside results.csv and prints the largest errors, when they occur, and the
# cost of each integrator per simulated second; docs/verification.md has the figures.
scenario: verify_body
description: "Semi-implicit Euler and RK4 at 1 ms against CVODE (rtol 1e-10), 10-minute tumble-arrest drill"
time: {start: 0, stop: 600, step: 0.001}
algorithm: gauss_seidel

components:
  operator:
    fmu: devices
  panel:
    fmu: panel_logic
    parameters:
      aah.deadband: 0.0087266     # 0.5 deg/s
      rtrn.speed: 0.2
      rtrn.radius: 1.0
      rtrn.tolerance: 0.02
  body_sie:
    fmu: body_dynamics
    parameters:
      mass: 270
      r0.x: 1.0                   # 1 m out from the handrail (the origin)
      v0.x: 0.29
      v0.y: 0.06
      omega0.x: 0.1745            # 10 deg/s roll
      omega0.y: 0.1745            # 10 deg/s pitch
      integrator: semi_implicit_euler
      max_step: 0.001
  body_rk4:
    fmu: body_dynamics
    parameters:
      mass: 270
      r0.x: 1.0
      v0.x: 0.29
      v0.y: 0.06
      omega0.x: 0.1745
      omega0.y: 0.1745
      integrator: rk4
      max_step: 0.001
  body_fine:
    fmu: body_dynamics
    parameters:
      mass: 270
      r0.x: 1.0
      v0.x: 0.29
      v0.y: 0.06
      omega0.x: 0.1745
      omega0.y: 0.1745
      integrator: rk4
      max_step: 0.00005
  reference:
    fmu: body_reference
    parameters:
      mass: 270
      r0.x: 1.0
      v0.x: 0.29
      v0.y: 0.06
      omega0.x: 0.1745
      omega0.y: 0.1745
      rtol: 1e-10
      atol: 1e-12

connections:
  - {from: operator, to: panel,
     variables: [pwr_switch, mode_switch, joy.x, joy.y, joy.z, joy.rot, aah_button, rtrn_button]}
  - {from: reference, to: panel, variables: [r, v, q, omega]}
  - {from: panel.force, to: body_sie.force}
  - {from: panel.torque, to: body_sie.torque}
  - {from: panel.force, to: body_rk4.force}
  - {from: panel.torque, to: body_rk4.torque}
  - {from: panel.force, to: reference.force}
  - {from: panel.torque, to: reference.torque}
  - {from: panel.force, to: body_fine.force}
  - {from: panel.torque, to: body_fine.torque}

record:
  variables: [reference.r, reference.q, reference.omega, panel.thrusters_on]
  every: 100                      # a row every 0.1 s, in results.csv and divergence.csv

drill:
  operator: operator
  script:
    - {at: 1.0, set: pwr_switch, to: 1}
    - {at: 2.0, press: aah_button, for: 0.3}
    - {at: 20.0, press: rtrn_button, for: 0.3}

compare:
  - {name: sie_vs_cvode, a: body_sie, b: reference, variables: [r, q, omega]}
  - {name: rk4_vs_cvode, a: body_rk4, b: reference, variables: [r, q, omega]}
  - {name: rk4_vs_fine, a: body_rk4, b: body_fine, variables: [r, q, omega]}
  - {name: cvode_vs_fine, a: reference, b: body_fine, variables: [r, q, omega]}

metrics:
  time_to_arrest:   {kind: settle, of: [reference.omega.x, reference.omega.y, reference.omega.z], within: 0.0175, unit: s}
  thruster_seconds: {kind: integral, of: [panel.thrusters_on], unit: s}
  final_distance:   {kind: final, of: [reference.r.x, reference.r.y, reference.r.z], norm: true, unit: m}

pass:
  - {metric: sie_vs_cvode.r, below: 0.05}     # the paper's integrator: within 5 cm in 10 min
  - {metric: rk4_vs_fine.r, below: 1.0e-8}    # RK4 at 1 ms has converged (its own error)
  - {metric: rk4_vs_cvode.q, below: 1.0e-4}   # the reference agrees with it to 0.006 deg
