# The tracker link, shared by the operator (components/devices) and `lifeline stream`
# (master/cli): the packet the headset's process sends (packet), the UDP channel that carries
# it, both ends (udp_bridge), the mapping from raw device readings to the paper's coordinates
# (mapping) and recorded traces of either (trace).
add_library(lifeline_tracker STATIC packet.cpp mapping.cpp trace.cpp udp_bridge.cpp)
target_include_directories(lifeline_tracker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The glove's flex range (M2) is the hands' joint table, from world/.
target_link_libraries(lifeline_tracker PUBLIC Threads::Threads lifeline_common
                      PRIVATE lifeline_world Eigen3::Eigen lifeline_warnings)
