# coordinator: gait, references and the ADMM loop (to come); the stand controller now.
add_library(splitmpc_coordinator stand_controller.cpp)
target_include_directories(splitmpc_coordinator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_coordinator PUBLIC splitmpc_model splitmpc_lcmtypes)

add_executable(splitmpc_coordinator_exe splitmpc_coordinator_main.cpp)
set_target_properties(splitmpc_coordinator_exe PROPERTIES OUTPUT_NAME splitmpc_coordinator)
target_link_libraries(splitmpc_coordinator_exe PRIVATE splitmpc_coordinator splitmpc_lcm)
