# The layering check (cmake/LifelineLayers.cmake) on a small project shaped like this one: a
# master library that reaches a components/ library through a shared one, directly, through a
# static library's private link or by an include folder is refused at configure time, naming
# the chain; a master that links only the shared layer configures, and so does one whose
# forbidden link is explicitly allowed.
foreach(case clean allow direct through_shared private_link include)
  add_test(NAME layers_${case}
           COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/project
                   -B ${CMAKE_CURRENT_BINARY_DIR}/${case} -DCASE=${case}
                   -DLIFELINE_SOURCE_DIR=${CMAKE_SOURCE_DIR})
endforeach()
set_tests_properties(layers_clean layers_allow PROPERTIES FAIL_REGULAR_EXPRESSION "layering:")
set_tests_properties(layers_direct PROPERTIES PASS_REGULAR_EXPRESSION
  "  master_app -> device_model\n +'device_model' is defined in [^\n]*/project/components\n")
set_tests_properties(layers_through_shared PROPERTIES PASS_REGULAR_EXPRESSION
  "  master_lib -> packet -> device_model\n +'device_model' is defined in")
set_tests_properties(layers_private_link PROPERTIES PASS_REGULAR_EXPRESSION
  "  master_lib -> packet_static -> device_model\n +'device_model' is defined in")
set_tests_properties(layers_include PROPERTIES PASS_REGULAR_EXPRESSION
  "  master_lib -> sdk_headers\n +'sdk_headers' includes [^\n]*/project/components/sdk\n")
