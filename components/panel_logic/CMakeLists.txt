add_library(panel_logic_model STATIC panel_logic.cpp)
target_include_directories(panel_logic_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${LIFELINE_SDK_DIR})  # parameter_checks.h
target_link_libraries(panel_logic_model PUBLIC Eigen3::Eigen
                      PRIVATE lifeline_common lifeline_warnings)

lifeline_add_fmu(panel_logic SOURCES fmu.cpp LIBRARIES panel_logic_model world_interface)
