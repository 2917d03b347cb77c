# gait: the gaits' contact schedules and the MPC's references from the command (config/gait.yaml),
# one generator for the closed loop, the tests and the benchmarks. Above ocp/ (ocp::Reference),
# below coordinator/ and teleop/.
add_library(splitmpc_gait gait.cpp maneuver.cpp)
target_include_directories(splitmpc_gait PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_gait PUBLIC splitmpc_model splitmpc_ocp Eigen3::Eigen PRIVATE yaml-cpp)
# config/gait.yaml and config/maneuvers/ are read from the source tree at run time (defaultGaitSettingsPath).
target_compile_definitions(splitmpc_gait PRIVATE SPLITMPC_GAIT_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")
