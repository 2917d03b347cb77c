# Tests of ocp/ (label ocp).
add_executable(splitmpc_test_ocp
  test_main.cpp
  test_settings.cpp
  test_derivatives.cpp
  test_standing.cpp
  test_trot.cpp
  test_receding.cpp
  test_arm.cpp
  test_no_alloc.cpp
  test_hessian.cpp
  test_kkt_solver.cpp
)
# gait/ for the closed loop's references (test/common/gait_reference.hpp).
target_link_libraries(splitmpc_test_ocp PRIVATE splitmpc_test_alloc_counter splitmpc_ocp splitmpc_gait Catch2::Catch2)
target_include_directories(splitmpc_test_ocp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(splitmpc_test_ocp PRIVATE SPLITMPC_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")
splitmpc_catch_tests(splitmpc_test_ocp ocp)
