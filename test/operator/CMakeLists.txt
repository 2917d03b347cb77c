# Tests of operator/ (label operator): one file per module.
add_executable(splitmpc_test_operator test_keys.cpp test_command.cpp test_screen.cpp)
target_link_libraries(splitmpc_test_operator PRIVATE splitmpc_operator Catch2::Catch2WithMain)
splitmpc_catch_tests(splitmpc_test_operator operator)
