# Tests of ipc/ (label ipc).
add_executable(splitmpc_test_ipc
  test_main.cpp
  test_layout_spec.cpp
  test_segment.cpp
  test_link.cpp
  test_no_alloc.cpp
)
target_link_libraries(splitmpc_test_ipc PRIVATE splitmpc_test_alloc_counter splitmpc_ipc splitmpc_model Catch2::Catch2)
target_include_directories(splitmpc_test_ipc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
splitmpc_catch_tests(splitmpc_test_ipc ipc)
