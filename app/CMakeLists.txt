# What every program's main does alike: the command line's option pairs and the stop signals.
add_library(splitmpc_app program.cpp)
target_include_directories(splitmpc_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(splitmpc_app PUBLIC splitmpc_model)
