add_library(body_dynamics_model STATIC body_dynamics.cpp)
target_include_directories(body_dynamics_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(body_dynamics_model PUBLIC Eigen3::Eigen PRIVATE lifeline_warnings)

lifeline_add_fmu(body_dynamics SOURCES fmu.cpp LIBRARIES body_dynamics_model)
