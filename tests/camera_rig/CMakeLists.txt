lifeline_add_test(camera_rig_test SOURCES camera_rig_test.cpp
                  LIBRARIES camera_rig_model lifeline_test_allocations)
