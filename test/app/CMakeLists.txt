# Tests of app/ (label app).
add_executable(splitmpc_test_app test_program.cpp)
target_link_libraries(splitmpc_test_app PRIVATE splitmpc_app Catch2::Catch2WithMain)
splitmpc_catch_tests(splitmpc_test_app app)
