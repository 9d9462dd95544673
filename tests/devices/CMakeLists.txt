lifeline_add_test(devices_script_test SOURCES script_test.cpp drill_test.cpp
                  LIBRARIES devices_model lifeline_test_allocations)
lifeline_add_test(gestures_test SOURCES gestures_test.cpp LIBRARIES devices_model hand_dynamics_model)
