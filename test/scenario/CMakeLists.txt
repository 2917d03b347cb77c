# Scenario tests: whole processes, closed loop (label scenario).
add_test(NAME scenario.stand_loop_processes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stand_loop.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(scenario.stand_loop_processes PROPERTIES LABELS scenario TIMEOUT 120)
add_test(NAME scenario.mpc_loop_processes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpc_loop.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(scenario.mpc_loop_processes PROPERTIES LABELS scenario TIMEOUT 600)
add_test(NAME scenario.published_robot
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpc_loop.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} published)
set_tests_properties(scenario.published_robot PROPERTIES LABELS scenario TIMEOUT 300)
add_test(NAME scenario.stand_up
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stand_up.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(scenario.stand_up PROPERTIES LABELS scenario TIMEOUT 180)
