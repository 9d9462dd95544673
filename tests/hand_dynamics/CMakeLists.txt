lifeline_add_test(articulated_body_test SOURCES articulated_body_test.cpp
                  LIBRARIES hand_dynamics_model lifeline_test_allocations)
lifeline_add_test(constraint_solver_test SOURCES constraint_solver_test.cpp
                  LIBRARIES hand_dynamics_model)
lifeline_add_test(scene_test SOURCES scene_test.cpp
                  LIBRARIES hand_dynamics_model lifeline_test_allocations)
lifeline_add_test(collision_test SOURCES collision_test.cpp
                  LIBRARIES hand_dynamics_model lifeline_test_allocations)
