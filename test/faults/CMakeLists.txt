# Fault tests across processes (label faults).
add_test(NAME faults.bad_lcm_input
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_input.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(faults.bad_lcm_input PROPERTIES LABELS faults TIMEOUT 180)

add_executable(splitmpc_test_faults test_solver_faults.cpp)
target_link_libraries(splitmpc_test_faults PRIVATE splitmpc_runtime splitmpc_coordinator Catch2::Catch2)
target_include_directories(splitmpc_test_faults PRIVATE ${PROJECT_SOURCE_DIR}/test)
add_dependencies(splitmpc_test_faults splitmpc_subsystem_solver_exe)
splitmpc_catch_tests(splitmpc_test_faults faults)

add_test(NAME faults.bad_config_stops_startup
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_config.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(faults.bad_config_stops_startup PROPERTIES LABELS faults TIMEOUT 120)

# Bounded, seeded fuzzing of the YAML/URDF loaders, --cores and the LCM decoders (test_fuzz.cpp).
add_executable(splitmpc_test_fuzz test_fuzz.cpp)
target_link_libraries(splitmpc_test_fuzz PRIVATE splitmpc_runtime splitmpc_coordinator splitmpc_simulator splitmpc_lcm yaml-cpp Catch2::Catch2)
target_compile_definitions(splitmpc_test_fuzz PRIVATE SPLITMPC_TEST_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")
catch_discover_tests(splitmpc_test_fuzz EXTRA_ARGS --warn NoTests PROPERTIES LABELS faults TIMEOUT 120)

add_test(NAME faults.launcher_process_dies
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launcher_faults.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(faults.launcher_process_dies PROPERTIES LABELS faults TIMEOUT 180)

add_test(NAME faults.demo_options COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/demo_options.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(faults.demo_options PROPERTIES LABELS faults TIMEOUT 60)
