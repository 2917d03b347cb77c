# One folder per module; each test carries its module's ctest label so that
# `ctest -L model` runs one module.

# Registers every Catch2 test case of `target` as a ctest test with label `label`. `--warn NoTests`
# makes a test whose name does not select its case fail instead of passing with nothing run (ctest
# splits names on ';', so such a case would otherwise pass silently).
function(splitmpc_catch_tests target label)
  catch_discover_tests(${target} EXTRA_ARGS --warn NoTests PROPERTIES LABELS ${label})
endfunction()

# The allocation counter shared by the no-allocation tests (replaces malloc in the executables
# that link it; see common/alloc_counter.hpp).
add_library(splitmpc_test_alloc_counter OBJECT common/alloc_counter.cpp)
target_include_directories(splitmpc_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(lcm)
add_subdirectory(model)
add_subdirectory(simulator)
add_subdirectory(kkt)
add_subdirectory(ocp)
add_subdirectory(ipc)
add_subdirectory(gait)
add_subdirectory(coordinator)
add_subdirectory(scenario)
add_subdirectory(admm)
add_subdirectory(runtime)
add_subdirectory(faults)
add_subdirectory(teleop)
add_subdirectory(app)
add_subdirectory(architecture)
