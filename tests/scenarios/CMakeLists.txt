# scenario_test also hands drills to the devices (their JSON, read back by the operator's own
# reader) and initialises the project's operator on drills it cannot play.
lifeline_add_test(scenario_test SOURCES scenario_test.cpp
                  LIBRARIES lifeline_scenario lifeline_master devices_model
                  DEPENDS body_dynamics_fmu panel_logic_fmu devices_fmu)

# scenarios/hand_flips_pwr.yaml: its poses checked by the hand's forward kinematics, and the
# drill run end to end (devices -> hand_dynamics -> panel_logic).
lifeline_add_test(hand_scenario_test SOURCES hand_scenario_test.cpp
                  LIBRARIES lifeline_scenario lifeline_master devices_model hand_dynamics_model
                  DEPENDS lifeline devices_fmu hand_dynamics_fmu panel_logic_fmu)

# A recorded session streamed over UDP into a real-time run, against the same trace from file.
# And the live drill as shipped, with its window on a private Xvfb.
lifeline_add_test(live_bridge_test SERIAL SOURCES live_bridge_test.cpp
                  DEPENDS lifeline devices_fmu hand_dynamics_fmu panel_logic_fmu body_dynamics_fmu
                          camera_rig_fmu stereo_render_fmu)
