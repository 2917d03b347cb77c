# LCM message types, generated at build time into the build tree:
#   C++ headers  -> ${CMAKE_BINARY_DIR}/lcmtypes/cpp/splitmpc/*.hpp   (target splitmpc_lcmtypes)
#   Java classes -> ${CMAKE_BINARY_DIR}/lcmtypes/splitmpc_lcmtypes.jar (target splitmpc_lcmtypes_jar)
# Nothing generated is written to the source tree.

set(SPLITMPC_LCM_TYPES
  lcmt_robot_state
  lcmt_joint_command
  lcmt_user_command
  lcmt_mpc_telemetry)
set(SPLITMPC_LCM_TYPES ${SPLITMPC_LCM_TYPES} PARENT_SCOPE)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR})
set(cpp_dir ${gen_dir}/cpp)
set(java_dir ${gen_dir}/java)
set(class_dir ${gen_dir}/classes)
set(jar ${gen_dir}/splitmpc_lcmtypes.jar)

set(lcm_files "")
set(hpp_files "")
set(java_files "")
foreach(type ${SPLITMPC_LCM_TYPES})
  list(APPEND lcm_files ${CMAKE_CURRENT_SOURCE_DIR}/${type}.lcm)
  list(APPEND hpp_files ${cpp_dir}/splitmpc/${type}.hpp)
  list(APPEND java_files ${java_dir}/splitmpc/${type}.java)
endforeach()

add_custom_command(
  OUTPUT ${hpp_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cpp_dir}
  COMMAND ${LCM_GEN} -x --cpp-hpath ${cpp_dir} ${lcm_files}
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen: C++ headers for the splitmpc LCM types"
  VERBATIM)

add_custom_command(
  OUTPUT ${jar}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${java_dir} ${class_dir}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${java_dir} ${class_dir}
  COMMAND ${LCM_GEN} -j --jpath ${java_dir} ${lcm_files}
  COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${class_dir} ${java_files}
  COMMAND ${Java_JAR_EXECUTABLE} cf ${jar} -C ${class_dir} .
  DEPENDS ${lcm_files}
  COMMENT "lcm-gen: Java classes and jar for lcm-spy"
  VERBATIM)

add_custom_target(splitmpc_lcmtypes_gen DEPENDS ${hpp_files})
add_custom_target(splitmpc_lcmtypes_jar ALL DEPENDS ${jar})
set(SPLITMPC_LCM_JAR ${jar} CACHE INTERNAL "The generated Java jar of the LCM types")

add_library(splitmpc_lcmtypes INTERFACE)
add_dependencies(splitmpc_lcmtypes splitmpc_lcmtypes_gen)
target_include_directories(splitmpc_lcmtypes INTERFACE ${cpp_dir})
target_link_libraries(splitmpc_lcmtypes INTERFACE PkgConfig::LCM)

# Small helpers for every LCM user: the default URL and the isolation guard.
add_library(splitmpc_lcm lcm_network.cpp sample_messages.cpp decode_checked.cpp)
target_include_directories(splitmpc_lcm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_lcm PUBLIC splitmpc_lcmtypes)

add_executable(splitmpc_lcm_probe lcm_probe_main.cpp)
target_link_libraries(splitmpc_lcm_probe PRIVATE splitmpc_lcm)
