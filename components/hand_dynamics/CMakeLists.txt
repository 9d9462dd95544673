# The hands' numerical core (section 3 of the seed paper) on world's hands and panel
# (world/hand.h, world/panel.h): ABA (2), RNEA and CRBA (checks), the Delassus matrix by test
# forces, PGS and Lemke for (4), and the semi-implicit Euler step (3)-(7). No FMI yet.
add_library(hand_dynamics_model STATIC
  articulated_body.cpp
  rnea.cpp
  crba.cpp
  delassus.cpp
  projected_gauss_seidel.cpp
  lemke.cpp
  semi_implicit_euler.cpp
  collision.cpp)
target_include_directories(hand_dynamics_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${LIFELINE_SDK_DIR})  # substeps.h
target_link_libraries(hand_dynamics_model PUBLIC lifeline_world Eigen3::Eigen
                      PRIVATE lifeline_common lifeline_warnings)

# The panel's elements as bodies, and the scene that steps both hands and the panel together.
target_sources(hand_dynamics_model PRIVATE panel_elements.cpp scene.cpp)

lifeline_add_fmu(hand_dynamics SOURCES fmu.cpp LIBRARIES hand_dynamics_model world_interface)
