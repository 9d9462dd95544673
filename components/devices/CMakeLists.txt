# The operator: scripted drills (script, gestures) and the drill a master hands over (drill);
# recorded sessions, live trackers over UDP and the raw-device mapping come from tracker/.
# The hands' table and kinematics and the panel's layout come from world/ (one description
# of the geometry).
add_library(devices_model STATIC script.cpp drill.cpp gestures.cpp)
target_include_directories(devices_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(devices_model PUBLIC lifeline_world lifeline_tracker Threads::Threads
                      PRIVATE lifeline_common lifeline_warnings)

lifeline_add_fmu(devices SOURCES fmu.cpp LIBRARIES devices_model world_interface)
