# Tests of the LCM types (label lcm).
add_executable(test_lcm test_lcm_types.cpp test_latest_message.cpp)
target_link_libraries(test_lcm PRIVATE splitmpc_lcm Catch2::Catch2WithMain)
# The udpm:// round trip must never reach a real network: every test command of
# this executable (and Catch2's discovery) runs inside a fresh private namespace.
set_target_properties(test_lcm PROPERTIES CROSSCOMPILING_EMULATOR ${PROJECT_SOURCE_DIR}/scripts/netns-run)
splitmpc_catch_tests(test_lcm lcm)

# Every generated Java class loads by name next to lcm.jar.
set(java_test_dir ${CMAKE_CURRENT_BINARY_DIR}/java)
add_custom_command(
  OUTPUT ${java_test_dir}/LoadLcmTypes.class
  COMMAND ${CMAKE_COMMAND} -E make_directory ${java_test_dir}
  COMMAND ${Java_JAVAC_EXECUTABLE} -cp ${LCM_JAR} -d ${java_test_dir} ${CMAKE_CURRENT_SOURCE_DIR}/LoadLcmTypes.java
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/LoadLcmTypes.java
  VERBATIM)
add_custom_target(test_lcm_java ALL DEPENDS ${java_test_dir}/LoadLcmTypes.class)
set(java_classes "")
foreach(type ${SPLITMPC_LCM_TYPES})
  list(APPEND java_classes splitmpc.${type})
endforeach()
add_test(NAME lcm.java_classes_load_by_name
  COMMAND ${Java_JAVA_EXECUTABLE} -cp ${LCM_JAR}:${SPLITMPC_LCM_JAR}:${java_test_dir} LoadLcmTypes ${java_classes})
set_tests_properties(lcm.java_classes_load_by_name PROPERTIES LABELS lcm)
