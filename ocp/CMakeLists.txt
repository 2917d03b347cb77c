# ocp: the whole-body OCP of one subsystem (or of the whole robot) on Ipopt.
add_library(splitmpc_ocp
  settings.cpp
  subsystem.cpp
  partition.cpp
  reference.cpp
  problem.cpp
  ocp_nlp.cpp
  ocp_nlp_hessian.cpp
  solver.cpp
  kkt_solver.cpp
  packing.cpp
)
target_include_directories(splitmpc_ocp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_ocp PUBLIC splitmpc_model splitmpc_kkt splitmpc::ipopt Eigen3::Eigen PRIVATE yaml-cpp)
# config/ocp.yaml is read from the source tree at run time (defaultOcpSettingsPath).
target_compile_definitions(splitmpc_ocp PRIVATE SPLITMPC_OCP_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")

