# Benchmark suites: one executable splitmpc_bench_<suite> per suite, run by
# scripts/bench SUITE, each writing build/bench/<suite>.json through report.hpp.
add_library(splitmpc_bench report.cpp)
target_include_directories(splitmpc_bench PUBLIC ${PROJECT_SOURCE_DIR})
# The default --out: <build>/bench wherever a suite is started from (not a folder of the working directory).
target_compile_definitions(splitmpc_bench PRIVATE SPLITMPC_BENCH_OUT_DIR="${CMAKE_BINARY_DIR}/bench")

function(splitmpc_add_bench suite source)
  add_executable(splitmpc_bench_${suite} ${source})
  target_link_libraries(splitmpc_bench_${suite} PRIVATE splitmpc_bench ${ARGN})
  set_target_properties(splitmpc_bench_${suite} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

# Suites (one line each).
splitmpc_add_bench(lcm lcm.cpp splitmpc_lcm)
splitmpc_add_bench(model model.cpp splitmpc_model splitmpc_simulator)
splitmpc_add_bench(simulator simulator.cpp splitmpc_simulator)
splitmpc_add_bench(ocp ocp.cpp splitmpc_ocp splitmpc_gait)
splitmpc_add_bench(runtime runtime.cpp splitmpc_runtime splitmpc_gait)
splitmpc_add_bench(admm admm.cpp splitmpc_admm splitmpc_ocp)
splitmpc_add_bench(trials trials.cpp splitmpc_model)
target_compile_definitions(splitmpc_bench_trials PRIVATE SPLITMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPLITMPC_BUILD_DIR="${CMAKE_BINARY_DIR}")
splitmpc_add_bench(soak soak.cpp)
target_compile_definitions(splitmpc_bench_soak PRIVATE SPLITMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPLITMPC_BUILD_DIR="${CMAKE_BINARY_DIR}")
splitmpc_add_bench(paper paper.cpp splitmpc_admm splitmpc_gait)
target_compile_definitions(splitmpc_bench_paper PRIVATE SPLITMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPLITMPC_BUILD_DIR="${CMAKE_BINARY_DIR}")
