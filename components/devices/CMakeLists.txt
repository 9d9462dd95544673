# The operator: scripted drills (script, gestures), recorded sessions (trace), live trackers
# over UDP (packet, udp_bridge), and the mapping from raw device readings to the paper's
# coordinates. The hands' table and kinematics and the panel's layout come from world/ (one
# description of the geometry).
add_library(devices_model STATIC script.cpp gestures.cpp mapping.cpp trace.cpp packet.cpp
                          udp_bridge.cpp)
target_include_directories(devices_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devices_model PUBLIC lifeline_world Threads::Threads
                      PRIVATE lifeline_warnings)

lifeline_add_fmu(devices SOURCES fmu.cpp LIBRARIES devices_model world_interface)
