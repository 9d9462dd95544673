lifeline_add_test(body_dynamics_test SOURCES body_dynamics_test.cpp
                  LIBRARIES body_dynamics_model lifeline_test_allocations)
lifeline_add_test(reference_test SOURCES reference_test.cpp LIBRARIES body_reference_model)
