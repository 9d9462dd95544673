# The virtual camera's gimbal (section 7 of the seed paper): three rings on DC motors under PD
# control, integrated by RK4 in fixed sub-steps. Plain C++ with no dependency beyond the
# standard library.
add_library(camera_rig_model STATIC camera_rig.cpp)
target_include_directories(camera_rig_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${LIFELINE_SDK_DIR})  # substeps.h, parameter_checks.h
target_link_libraries(camera_rig_model PRIVATE lifeline_common lifeline_warnings)

lifeline_add_fmu(camera_rig SOURCES fmu.cpp LIBRARIES camera_rig_model)
