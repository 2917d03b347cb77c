# The folders' include layering and the OCP's vocabulary, read from the sources (layers.sh).
add_test(NAME architecture.layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.layers PROPERTIES LABELS architecture)
