# teleop: the keyboard controller (scripts/teleop). The library holds what is tested without a
# terminal (keys, the command they make within the coordinator's limits, the screen's text); the
# thin main does the terminal and LCM.
add_library(splitmpc_teleop_core keys.cpp command.cpp screen.cpp)
target_include_directories(splitmpc_teleop_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_teleop_core PUBLIC splitmpc_gait splitmpc_lcmtypes PRIVATE yaml-cpp)
# config/teleop.yaml is read from the source tree at run time (defaultTeleopSettingsPath).
target_compile_definitions(splitmpc_teleop_core PRIVATE SPLITMPC_TELEOP_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")

add_executable(splitmpc_teleop splitmpc_teleop_main.cpp)
target_link_libraries(splitmpc_teleop PRIVATE splitmpc_teleop_core splitmpc_lcm splitmpc_app)
