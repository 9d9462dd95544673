# The default drill (tumble_arrest.yaml) flown with the hands: the whole chain of the seed's
# functional scheme (figure 7), devices -> hand_dynamics -> panel_logic -> body_dynamics, and
# the trainee's view (camera_rig -> stereo_render). No reading is set directly: the scripted
# operator's gestures move the hands' fingers, and the fingers operate the panel, as on
# SAFER's hand controller: the left hand the switches and RTRN, the right hand the grip. They
# switch PWR on, engage attitude hold with the joystick's button, select TRAN, grasp the
# joystick and push it forward, and press RTRN; the head looks down at the hand controller
# while the hand works it and out again in between. The drill passes on the same criteria as
# tumble_arrest.yaml and writes view.mp4, the trainee's stereo view, into the run's folder.
scenario: tumble_arrest_hands
description: "Arrest the tumble and return, every command given by the virtual hand's fingers"
time: {start: 0, stop: 150, step: 0.001}   # hand_dynamics' dt is 1 ms
algorithm: gauss_seidel

components:
  operator:
    fmu: devices
  hands:
    fmu: hand_dynamics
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
  rig:
    fmu: camera_rig
  view:
    fmu: stereo_render
    parameters:
      width: 480                  # per eye: a reduced resolution, so that the run keeps to
      height: 540                 #   real time on two cores
      frame_rate: 25
      output: view.mp4

connections:
  - {from: operator, to: hands, variables: [left.qd, right.qd, left.qd_dot, right.qd_dot]}
  - {from: hands, to: panel,
     variables: [pwr_switch, mode_switch, joy.x, joy.y, joy.z, joy.rot, aah_button, rtrn_button]}
  - {from: panel.force, to: body.force}
  - {from: panel.torque, to: body.torque}
  - {from: body, to: panel, variables: [r, v, q, omega]}
  - {from: operator, to: rig, variables: [head.yaw, head.pitch, head.roll]}
  - {from: rig, to: view, variables: [camera.yaw, camera.pitch, camera.roll]}
  - {from: body, to: view, variables: [r, q]}
  - {from: hands, to: view,
     variables: [left.q, right.q,
                 pwr_switch, mode_switch, joy.x, joy.y, joy.z, joy.rot, aah_button, rtrn_button]}
  - {from: panel.force, to: view.force}
  - {from: panel.torque, to: view.torque}

record:
  variables: [body.r, body.v, body.q, body.omega, panel.powered, panel.mode, panel.aah_active,
              panel.rtrn_active, panel.thrusters_on, panel.force, panel.torque,
              hands.pwr_switch, hands.mode_switch, hands.joy, hands.aah_button,
              hands.rtrn_button, hands.contacts, hands.penetration, view.frames, view.frame_time]
  every: 10

drill:
  operator: operator
  script:
    - {at: 0.0, move: head.pitch, to: -0.9, over: 0.6}   # look down at the hand controller
    - {at: 0.5, left: flip pwr_switch on}                 # the switches are the left hand's
    - {at: 2.2, left: release}                            # back to where it waits
    - {at: 2.2, right: press aah_button for 0.3}
    - {at: 4.0, right: release}
    - {at: 4.0, move: head.pitch, to: 0, over: 1.0}      # look out while the tumble stops
    - {at: 11.0, move: head.pitch, to: -0.9, over: 0.8}
    - {at: 12.0, left: flip mode_switch on}
    - {at: 13.7, left: release}
    - {at: 14.0, right: grasp joystick}
    - {at: 15.4, right: deflect joy.x 1 over 0.5}          # TRAN: +x thrust while held
    - {at: 16.4, right: deflect joy.x 0 over 0.5}
    - {at: 16.9, right: release}                          # let the grip go
    - {at: 19.0, left: press rtrn_button for 0.3}
    - {at: 20.8, left: release}
    - {at: 21.0, move: head.pitch, to: 0, over: 1.0}      # and watch the way back

metrics:
  time_to_arrest:   {kind: settle, of: [body.omega.x, body.omega.y, body.omega.z], within: 0.0175, unit: s}
  time_to_return:   {kind: settle, of: [body.r.x, body.r.y, body.r.z], norm: true, within: 1.0, unit: s}
  thruster_seconds: {kind: integral, of: [panel.thrusters_on], unit: s}
  final_distance:   {kind: final, of: [body.r.x, body.r.y, body.r.z], norm: true, unit: m}
  peak_distance:    {kind: max, of: [body.r.x, body.r.y, body.r.z], norm: true, unit: m}
  final_rate:       {kind: final, of: [body.omega.x, body.omega.y, body.omega.z], norm: true, unit: rad/s}
  peak_joy_x:       {kind: max, of: [hands.joy.x], unit: ""}
  peak_penetration: {kind: max, of: [hands.penetration], unit: m}

pass:
  - {metric: time_to_arrest, below: 20}        # |omega| < 1 deg/s on every axis, for good
  - {metric: final_rate, below: 0.0151}        # inside the 0.5 deg/s dead zone on all axes
  - {metric: time_to_return, below: 150}       # back within l and staying there
  - {metric: final_distance, below: 1.0}
  - {metric: thruster_seconds, below: 230}     # SAFER's gas: about 230 thruster-seconds
  - {metric: peak_joy_x, above: 0.5}           # the joystick really was deflected
