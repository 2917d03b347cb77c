# The consensus ADMM over the subsystems of a partition: its settings and the local problems' OCP
# settings they imply (settings), the transport-free core and the driver (admm), the transport
# interface and the in-process transport. Above ocp/, below coordinator/ and runtime/.
add_library(splitmpc_admm settings.cpp admm.cpp in_process_transport.cpp)
target_include_directories(splitmpc_admm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_admm PUBLIC splitmpc_model splitmpc_ocp Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_definitions(splitmpc_admm PRIVATE SPLITMPC_ADMM_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")
