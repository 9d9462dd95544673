# The default drill (tumble_arrest.yaml) as the trainee sees it: the same components, script
# and criteria, with stereo_render drawing the helmet's stereo pair from the body's pose, the
# panel's readings and the thrust commands, into view.mp4 in the run's folder.
scenario: tumble_arrest_view
extends: tumble_arrest.yaml
description: "The tumble-arrest drill, rendered: the trainee's stereo view as a video"

components:
  view:
    fmu: stereo_render
    parameters:
      width: 720                  # per eye; the headset's panels are 1080 x 1200
      height: 800
      frame_rate: 10
      output: view.mp4

connections:
  - {from: body, to: view, variables: [r, q]}
  - {from: panel.force, to: view.force}
  - {from: panel.torque, to: view.torque}
  - {from: operator, to: view,
     variables: [pwr_switch, mode_switch, joy.x, joy.y, joy.z, joy.rot, aah_button, rtrn_button]}
