lifeline_add_test(devices_script_test SOURCES script_test.cpp
                  LIBRARIES devices_model lifeline_test_allocations)
lifeline_add_test(packet_test SOURCES packet_test.cpp udp_bridge_test.cpp LIBRARIES devices_model)
lifeline_add_test(gestures_test SOURCES gestures_test.cpp LIBRARIES devices_model hand_dynamics_model)
lifeline_add_test(trace_test SOURCES mapping_test.cpp trace_test.cpp
                  LIBRARIES devices_model lifeline_test_allocations)
