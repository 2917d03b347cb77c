# simulator: MJCF generated from the robot description, and the MuJoCo simulator process.

# Debian 12's libmujoco-dev exports /usr/include/libqhull_r/ in mujoco::mujoco's include path, but
# that folder belongs to libqhull-dev, which the package does not depend on (MuJoCo's public headers
# do not need it). Keep only the include folders that exist so the build works either way.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
set(_mujoco_existing_includes "")
foreach(_dir IN LISTS _mujoco_includes)
  if(EXISTS "${_dir}")
    list(APPEND _mujoco_existing_includes "${_dir}")
  endif()
endforeach()
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing_includes}")

add_library(splitmpc_simulator
  mjcf.cpp
  simulator_config.cpp
  simulator.cpp
)
target_include_directories(splitmpc_simulator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_simulator PUBLIC splitmpc_model splitmpc_lcm mujoco::mujoco Eigen3::Eigen yaml-cpp)

# Viewer and PNG recorder: only the executable links GLFW and libpng (Debian libglfw3-dev, libpng-dev).
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
find_package(PNG REQUIRED)
add_library(splitmpc_simulator_render render.cpp)
target_include_directories(splitmpc_simulator_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_simulator_render PUBLIC mujoco::mujoco PRIVATE PkgConfig::GLFW3 PNG::PNG)

add_executable(splitmpc_simulator_exe splitmpc_simulator_main.cpp)
set_target_properties(splitmpc_simulator_exe PROPERTIES OUTPUT_NAME splitmpc_simulator)
target_compile_definitions(splitmpc_simulator_exe PRIVATE SPLITMPC_CONFIG_DIR="${SPLITMPC_CONFIG_DIR}")
target_link_libraries(splitmpc_simulator_exe PRIVATE splitmpc_simulator splitmpc_simulator_render splitmpc_lcm)
