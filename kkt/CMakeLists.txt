# kkt: the stage-wise Riccati recursion for the Newton systems of optimal control problems (knows
# neither Ipopt nor the robot; ocp/kkt_solver.cpp maps Ipopt's system onto it).
add_library(splitmpc_kkt riccati.cpp)
target_include_directories(splitmpc_kkt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_kkt PUBLIC Eigen3::Eigen)
