# Tests of gait/ (label gait).
add_executable(splitmpc_test_gait test_gait.cpp)
target_link_libraries(splitmpc_test_gait PRIVATE splitmpc_test_alloc_counter splitmpc_gait Catch2::Catch2WithMain)
splitmpc_catch_tests(splitmpc_test_gait gait)
add_executable(splitmpc_test_maneuver test_maneuver.cpp)
target_link_libraries(splitmpc_test_maneuver PRIVATE splitmpc_test_alloc_counter splitmpc_gait Catch2::Catch2WithMain)
splitmpc_catch_tests(splitmpc_test_maneuver gait)
