# Tests of runtime/ (label ipc: the issue's runtime tests): packing, the solver processes against
# the in-process driver, layout refusal, children ending with their coordinator, signals.
add_executable(splitmpc_test_runtime
  test_main.cpp
  test_packing.cpp
  test_processes.cpp
  test_no_alloc.cpp
  test_cpu_latency.cpp
)
target_link_libraries(splitmpc_test_runtime PRIVATE splitmpc_test_alloc_counter splitmpc_runtime splitmpc_coordinator Catch2::Catch2)
target_include_directories(splitmpc_test_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(splitmpc_test_runtime PRIVATE SPLITMPC_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}"
  SPLITMPC_COORDINATOR_EXE="$<TARGET_FILE:splitmpc_coordinator_exe>"
  SPLITMPC_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-runtime")
add_dependencies(splitmpc_test_runtime splitmpc_subsystem_solver_exe splitmpc_coordinator_exe)
splitmpc_catch_tests(splitmpc_test_runtime ipc)
