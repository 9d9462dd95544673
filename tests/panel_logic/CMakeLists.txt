lifeline_add_test(panel_logic_test SOURCES panel_logic_test.cpp LIBRARIES panel_logic_model body_dynamics_model)
lifeline_add_test(relay_switching_test SOURCES relay_switching_test.cpp
                  LIBRARIES panel_logic_model body_dynamics_model body_reference_model)
