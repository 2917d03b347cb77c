# coordinator: gait, references and the ADMM loop (to come); the stand controller now.
add_library(splitmpc_coordinator stand_controller.cpp mpc_controller.cpp gait.cpp)
target_include_directories(splitmpc_coordinator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_coordinator PUBLIC splitmpc_admm splitmpc_model splitmpc_lcmtypes splitmpc_ocp PRIVATE yaml-cpp)
# config/admm.yaml is read from the source tree at run time (defaultAdmmSettingsPath).
target_compile_definitions(splitmpc_coordinator PRIVATE SPLITMPC_GAIT_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")

add_executable(splitmpc_coordinator_exe splitmpc_coordinator_main.cpp)
set_target_properties(splitmpc_coordinator_exe PROPERTIES OUTPUT_NAME splitmpc_coordinator)
target_link_libraries(splitmpc_coordinator_exe PRIVATE splitmpc_coordinator splitmpc_runtime splitmpc_lcm)
