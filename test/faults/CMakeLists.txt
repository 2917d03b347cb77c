# Fault tests across processes (label faults).
add_test(NAME faults.bad_lcm_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_input.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(faults.bad_lcm_input PROPERTIES LABELS faults TIMEOUT 180)
