# Tests of the ADMM over subsystems: partitions (ocp/partition) and admm/ (label admm).
add_executable(splitmpc_test_admm
  test_main.cpp
  test_partition.cpp
  test_core.cpp
  test_convergence.cpp
  test_centralized.cpp
  test_receding.cpp
)
target_link_libraries(splitmpc_test_admm PRIVATE splitmpc_admm splitmpc_gait splitmpc_ocp Catch2::Catch2)
# test/ocp for ocp_test_util.hpp (perturbed standing states), test/ for common/ (the shipped gait).
target_include_directories(splitmpc_test_admm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test/ocp
                           ${PROJECT_SOURCE_DIR}/test)
target_compile_definitions(splitmpc_test_admm PRIVATE SPLITMPC_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}"
  SPLITMPC_ADMM_OUTPUT_DIR="${CMAKE_BINARY_DIR}/admm")
splitmpc_catch_tests(splitmpc_test_admm admm)
