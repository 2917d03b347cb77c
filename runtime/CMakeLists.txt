# runtime: the multi-process ADMM runtime: run files and segment layout, the coordinator's
# shared-memory transport, the solver process's service loop, and the solver children.
add_library(splitmpc_runtime
  run_config.cpp
  shm_transport.cpp
  solver_service.cpp
  solver_processes.cpp
  process_runtime.cpp
  cpu_latency.cpp
)
target_include_directories(splitmpc_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_runtime PUBLIC splitmpc_coordinator splitmpc_ipc splitmpc_subsystem_solver)
target_compile_definitions(splitmpc_runtime PRIVATE
  SPLITMPC_SOLVER_EXE="$<TARGET_FILE:splitmpc_subsystem_solver_exe>")
