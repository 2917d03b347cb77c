# runtime: the multi-process ADMM runtime, in three libraries so that each side links only what it
# runs:
#   splitmpc_run_config      both sides: the run's robot, partition, settings and segment layout
#   splitmpc_solver_service  the solver process's side: one subsystem's request loop over the
#                            segment, and the splitmpc_subsystem_solver program
#   splitmpc_runtime         the coordinator's side: the shared-memory transport, starting,
#                            pinning and replacing the solver processes, the CPU latency request
add_library(splitmpc_run_config run_config.cpp)
target_include_directories(splitmpc_run_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_run_config PUBLIC splitmpc_admm splitmpc_ipc splitmpc_ocp)

add_library(splitmpc_solver_service solver_service.cpp)
target_link_libraries(splitmpc_solver_service PUBLIC splitmpc_run_config)

add_executable(splitmpc_subsystem_solver_exe splitmpc_subsystem_solver_main.cpp)
set_target_properties(splitmpc_subsystem_solver_exe PROPERTIES OUTPUT_NAME splitmpc_subsystem_solver)
target_link_libraries(splitmpc_subsystem_solver_exe PRIVATE splitmpc_solver_service splitmpc_app)

add_library(splitmpc_runtime
  shm_transport.cpp
  solver_processes.cpp
  process_runtime.cpp
  cpu_latency.cpp
)
target_link_libraries(splitmpc_runtime PUBLIC splitmpc_run_config splitmpc_admm splitmpc_ipc)
target_compile_definitions(splitmpc_runtime PRIVATE
  SPLITMPC_SOLVER_EXE="$<TARGET_FILE:splitmpc_subsystem_solver_exe>")
