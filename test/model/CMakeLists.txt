# Tests of model/ (label model).
add_executable(splitmpc_test_model
  test_main.cpp
  test_robot_description.cpp
  test_model.cpp
  test_configuration.cpp
  test_kinematics.cpp
  test_dynamics.cpp
  test_mujoco.cpp
  test_no_alloc.cpp
)
target_link_libraries(splitmpc_test_model PRIVATE splitmpc_test_alloc_counter splitmpc_model splitmpc_simulator Catch2::Catch2)
target_include_directories(splitmpc_test_model PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(splitmpc_test_model PRIVATE
  SPLITMPC_TEST_MODEL_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SPLITMPC_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")
splitmpc_catch_tests(splitmpc_test_model model)
