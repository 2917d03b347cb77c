# One folder per module; each test carries its module's ctest label so that
# `ctest -L model` runs one module.
add_subdirectory(lcm)
add_subdirectory(model)
add_subdirectory(simulator)
add_subdirectory(ocp)
add_subdirectory(ipc)
add_subdirectory(coordinator)
add_subdirectory(scenario)
add_subdirectory(admm)
