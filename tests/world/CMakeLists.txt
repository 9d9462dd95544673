lifeline_add_test(hand_model_test SOURCES hand_model_test.cpp LIBRARIES lifeline_world)
lifeline_add_test(world_interface_test SOURCES world_interface_test.cpp
                  LIBRARIES world_interface pugixml::pugixml
                  DEPENDS hand_dynamics_fmu devices_fmu panel_logic_fmu stereo_render_fmu)
target_compile_definitions(world_interface_test PRIVATE
  LIFELINE_FMU_STAGING="${CMAKE_BINARY_DIR}/fmu_staging")
