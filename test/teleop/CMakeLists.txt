# Tests of teleop/ (label operator): one file per module, and the scripted session (the keyboard
# controller through a pseudo-terminal against the coordinator and simulator in lockstep).
add_executable(splitmpc_test_teleop test_keys.cpp test_command.cpp test_screen.cpp)
# The coordinator: the commands the keys make are ones its MPC controller takes.
target_link_libraries(splitmpc_test_teleop PRIVATE splitmpc_teleop_core splitmpc_coordinator Catch2::Catch2WithMain)
splitmpc_catch_tests(splitmpc_test_teleop operator)

add_executable(splitmpc_test_teleop_session_driver session_driver.cpp)
target_link_libraries(splitmpc_test_teleop_session_driver PRIVATE splitmpc_lcm)
add_test(NAME operator.session_lockstep
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/session.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(operator.session_lockstep PROPERTIES LABELS operator TIMEOUT 300)
