# ipc: the run's shared-memory segment (POSIX shm via Boost.Interprocess): layout spec and offsets,
# creation/attach with layout checks and stale-segment replacement, coordinator and solver links.
add_library(splitmpc_ipc
  layout_spec.cpp
  segment.cpp
  link.cpp
)
target_include_directories(splitmpc_ipc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_ipc PUBLIC Eigen3::Eigen Boost::headers Threads::Threads rt)
