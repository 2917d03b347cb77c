# Tests of kkt/ (label kkt).
add_executable(splitmpc_test_kkt test_main.cpp test_riccati.cpp)
target_link_libraries(splitmpc_test_kkt PRIVATE splitmpc_test_alloc_counter splitmpc_kkt Catch2::Catch2)
splitmpc_catch_tests(splitmpc_test_kkt kkt)
