# The default training drill: self-rescue after separation from the ISS (STS-64's SAFER
# self-rescue demonstration, and the emergency of section 6 of the VirSim paper).
#
# The cosmonaut has come loose 1 m from the handrail, drifting away at about 0.3 m/s and
# tumbling at about 10 deg/s in roll and pitch. The scripted operator switches the hand
# controller on, engages attitude hold (AAH) to arrest the tumble, then automatic return
# (RTRN) to fly back to the handrail. The drill passes when the rates are inside the dead
# zone and the cosmonaut is back within l = 1 m of the target, within the gas budget.
scenario: tumble_arrest
description: "Arrest a 10 deg/s two-axis tumble with AAH, then return with RTRN"
time: {start: 0, stop: 150, step: 0.01}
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
  body:
    fmu: body_dynamics
    parameters:
      mass: 270
      r0.x: 1.0                   # 1 m out from the handrail (the origin)
      v0.x: 0.29
      v0.y: 0.06
      omega0.x: 0.1745            # 10 deg/s roll
      omega0.y: 0.1745            # 10 deg/s pitch
      integrator: rk4

connections:
  - {from: operator, to: panel,
     variables: [pwr_switch, mode_switch, joy.x, joy.y, joy.z, joy.rot, aah_button, rtrn_button]}
  - {from: panel.force, to: body.force}
  - {from: panel.torque, to: body.torque}
  - {from: body, to: panel, variables: [r, v, q, omega]}

drill:
  operator: operator
  script:
    - {at: 1.0, set: pwr_switch, to: 1}
    - {at: 2.0, press: aah_button, for: 0.3}
    - {at: 20.0, press: rtrn_button, for: 0.3}

metrics:
  time_to_arrest:   {kind: settle, of: [body.omega.x, body.omega.y, body.omega.z], within: 0.0175, unit: s}
  time_to_return:   {kind: settle, of: [body.r.x, body.r.y, body.r.z], norm: true, within: 1.0, unit: s}
  thruster_seconds: {kind: integral, of: [panel.thrusters_on], unit: s}
  final_distance:   {kind: final, of: [body.r.x, body.r.y, body.r.z], norm: true, unit: m}
  peak_distance:    {kind: max, of: [body.r.x, body.r.y, body.r.z], norm: true, unit: m}
  final_rate:       {kind: final, of: [body.omega.x, body.omega.y, body.omega.z], norm: true, unit: rad/s}

pass:
  - {metric: time_to_arrest, below: 20}        # |omega| < 1 deg/s on every axis, for good
  - {metric: final_rate, below: 0.0151}        # inside the 0.5 deg/s dead zone on all axes (sqrt 3 eps)
  - {metric: time_to_return, below: 150}       # back within l and staying there
  - {metric: final_distance, below: 1.0}
  - {metric: thruster_seconds, below: 230}     # SAFER's gas: about 230 thruster-seconds
