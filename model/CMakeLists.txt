# model: robot description (YAML + URDF) and the rigid-body dynamics core (header templates on the
# scalar type: spatial.hpp, model.hpp, configuration.hpp, kinematics.hpp, dynamics.hpp).
add_library(splitmpc_model
  robot_description.cpp
  model.cpp
  limbs.cpp
)
target_include_directories(splitmpc_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_model PUBLIC Eigen3::Eigen yaml-cpp PkgConfig::URDFDOM)
# config/ is read from the source tree at run time (robotYamlPath).
target_compile_definitions(splitmpc_model PRIVATE SPLITMPC_MODEL_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}"
  SPLITMPC_PACKAGE_SHARE_DIR="${SPLITMPC_PACKAGE_SHARE_DIR}")
