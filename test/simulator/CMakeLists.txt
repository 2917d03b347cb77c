# Tests of simulator/ (label simulator).
add_executable(splitmpc_test_simulator
  test_main.cpp
  test_mjcf.cpp
  test_simulator_config.cpp
  test_simulator.cpp
  test_robots.cpp
)
target_link_libraries(splitmpc_test_simulator PRIVATE splitmpc_simulator Catch2::Catch2)
target_compile_definitions(splitmpc_test_simulator PRIVATE SPLITMPC_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")
splitmpc_catch_tests(splitmpc_test_simulator simulator)
add_test(NAME simulator.collada_to_stl COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/collada_to_stl.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(simulator.collada_to_stl PROPERTIES LABELS simulator)
