# Tests of coordinator/ (label coordinator).
add_executable(splitmpc_test_coordinator test_stand_controller.cpp test_mpc_controller.cpp)
target_link_libraries(splitmpc_test_coordinator PRIVATE splitmpc_coordinator Catch2::Catch2WithMain)
target_include_directories(splitmpc_test_coordinator PRIVATE ${PROJECT_SOURCE_DIR}/test)
splitmpc_catch_tests(splitmpc_test_coordinator coordinator)
