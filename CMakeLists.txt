cmake_minimum_required(VERSION 3.20)
project(splitmpc VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Options
# ---------------------------------------------------------------------------
option(SPLITMPC_WERROR "Treat compiler warnings as errors" OFF)
option(SPLITMPC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPLITMPC_BUILD_TESTS "Build the Catch2 test suite" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_compile_options(-Wall -Wextra)
if(SPLITMPC_WERROR)
  add_compile_options(-Werror)
endif()
if(SPLITMPC_SANITIZE)
  # -fno-sanitize=vptr: GCC 12's vptr check crashes inside LCM's C++ API (the static_cast of the C
  # callback's user_data in lcm-cpp-impl.hpp segfaults under it, also in a five-line program).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  # GCC 12 reports false maybe-uninitialized warnings inside libstdc++'s <regex> (pulled in by
  # Catch2) once the sanitizers instrument it; they are not in our code and not real.
  add_compile_options(-Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# ---------------------------------------------------------------------------
# Dependencies: Debian 12 packages only (scripts/install-deps installs them)
# ---------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(mujoco REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(Java 17 REQUIRED COMPONENTS Development Runtime)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java REQUIRED NO_DEFAULT_PATH)

# The robot descriptions and configs are read from the source tree at run time.
set(SPLITMPC_CONFIG_DIR "${PROJECT_SOURCE_DIR}/config")

# ---------------------------------------------------------------------------
# One library per folder; a thin main per process
# ---------------------------------------------------------------------------
add_subdirectory(lcmtypes)
add_subdirectory(model)
add_subdirectory(simulator)
add_subdirectory(ipc)
add_subdirectory(subsystem_solver)
add_subdirectory(coordinator)
add_subdirectory(runtime)
add_subdirectory(bench)

if(SPLITMPC_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_subdirectory(test)
endif()
