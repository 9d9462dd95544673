lifeline_add_test(packet_test SOURCES packet_test.cpp udp_bridge_test.cpp LIBRARIES lifeline_tracker)
# The mapping's glove range is checked against the hands' own table.
lifeline_add_test(trace_test SOURCES mapping_test.cpp trace_test.cpp
                  LIBRARIES lifeline_tracker hand_dynamics_model lifeline_test_allocations)
