add_library(body_dynamics_model STATIC body_dynamics.cpp)
target_include_directories(body_dynamics_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${LIFELINE_SDK_DIR})  # substeps.h, parameter_checks.h
target_link_libraries(body_dynamics_model PUBLIC Eigen3::Eigen
                      PRIVATE lifeline_common lifeline_warnings)

# The reference: the same right-hand side (derivative() of body_dynamics_model) integrated by
# SUNDIALS CVODE. The SUNDIALS shared libraries become run-time dependencies of whatever links
# this, the body_reference FMU included: resolved from the system (Debian 12: libsundials-cvode6;
# its libsundials_cvode.so.6 also carries the serial vector and the fixed-point solver, so with
# --as-needed that is the one NEEDED entry). The FMU archive does not bundle them.
add_library(body_reference_model STATIC body_reference.cpp)
target_include_directories(body_reference_model PRIVATE ${LIFELINE_SDK_DIR})  # parameter_checks.h
target_link_libraries(body_reference_model
  PUBLIC body_dynamics_model
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunnonlinsolfixedpoint lifeline_common
          lifeline_warnings)

# The ICD variables of a body, declared once for both FMUs.
add_library(body_interface STATIC body_interface.cpp)
target_link_libraries(body_interface PUBLIC lifeline_sdk body_dynamics_model PRIVATE lifeline_warnings)

lifeline_add_fmu(body_dynamics SOURCES fmu.cpp LIBRARIES body_interface body_dynamics_model)
lifeline_add_fmu(body_reference SOURCES reference_fmu.cpp
                 LIBRARIES body_interface body_reference_model)
