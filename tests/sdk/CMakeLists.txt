# The project's FMUs through nothing but the FMI 2.0 C API: dlopen, dlsym, the standard's
# calling sequence and state machine.
lifeline_add_test(fmi_api_test SOURCES fmi_api_test.cpp
                  LIBRARIES lifeline_fmi2 pugixml::pugixml ${CMAKE_DL_LIBS}
                  DEPENDS body_dynamics_fmu body_reference_fmu panel_logic_fmu devices_fmu
                          hand_dynamics_fmu camera_rig_fmu stereo_render_fmu)
target_compile_definitions(fmi_api_test PRIVATE
  LIFELINE_FMU_STAGING="${CMAKE_BINARY_DIR}/fmu_staging")
lifeline_add_test(substeps_test SOURCES substeps_test.cpp)
target_include_directories(substeps_test PRIVATE ${LIFELINE_SDK_DIR})
