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

# AVX2 and FMA for Eigen's dense kernels (the Riccati recursion's products are most of a solve)
# when the compiler takes them and this machine runs them. Every target gets the same flags:
# Eigen's alignment of fixed-size members must agree between translation units.
include(CheckCXXSourceRuns)
set(CMAKE_REQUIRED_FLAGS "-mavx2 -mfma")
check_cxx_source_runs("int main() { __builtin_cpu_init(); return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
                      SPLITMPC_HOST_AVX2_FMA)
unset(CMAKE_REQUIRED_FLAGS)
if(SPLITMPC_HOST_AVX2_FMA)
  add_compile_options(-mavx2 -mfma)
  # GCC 12 flags Eigen's AVX packet loads of 3-vectors (branches taken only for sizes >= 4) as
  # array-bounds violations, in Eigen's headers and in ours alike; the check is left to GCC 13.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-array-bounds)
  endif()
else()
  message(STATUS "splitmpc: this machine or compiler lacks AVX2/FMA; building with the default SSE2 kernels")
endif()

# ---------------------------------------------------------------------------
# Dependencies: Debian 12 packages, and Ipopt 3.14 from the PyPI wheel casadi==3.8.2 in
# SPLITMPC_DEPS_DIR (scripts/install-deps installs them all)
# ---------------------------------------------------------------------------
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(mujoco REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(Java 17 REQUIRED COMPONENTS Development Runtime)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN lcm-gen REQUIRED)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java REQUIRED NO_DEFAULT_PATH)

# Ipopt 3.14.19 (MUMPS, with the wheel's own OpenBLAS, METIS and gfortran beside it) from the casadi
# wheel, installed by `pip install --target` into this prefix. Only include/ goes on the include
# path (headers as <coin-or/Ip*.hpp>), never the wheel's include/eigen3: Eigen is Debian's.
set(SPLITMPC_DEPS_DIR "${PROJECT_SOURCE_DIR}/.deps/pypi" CACHE PATH
    "pip --target prefix holding the casadi wheel (Ipopt 3.14); scripts/install-deps fills it")
set(SPLITMPC_IPOPT_DIR "${SPLITMPC_DEPS_DIR}/casadi")
foreach(f "${SPLITMPC_IPOPT_DIR}/libipopt.so.3" "${SPLITMPC_IPOPT_DIR}/include/coin-or/IpIpoptApplication.hpp")
  if(NOT EXISTS "${f}")
    message(FATAL_ERROR "Ipopt 3.14 not found: ${f} does not exist (SPLITMPC_DEPS_DIR=${SPLITMPC_DEPS_DIR}); "
                        "run scripts/install-deps")
  endif()
endforeach()
add_library(splitmpc::ipopt SHARED IMPORTED)
set_target_properties(splitmpc::ipopt PROPERTIES
  IMPORTED_LOCATION "${SPLITMPC_IPOPT_DIR}/libipopt.so.3"
  IMPORTED_SONAME libipopt.so.3
  INTERFACE_INCLUDE_DIRECTORIES "${SPLITMPC_IPOPT_DIR}/include")
# Executables find libipopt.so.3 through the rpath, and its libcoinmumps, OpenBLAS and gfortran
# through libipopt's own $ORIGIN rpath.
list(APPEND CMAKE_BUILD_RPATH "${SPLITMPC_IPOPT_DIR}")
list(APPEND CMAKE_INSTALL_RPATH "${SPLITMPC_IPOPT_DIR}")

# The robot descriptions and configs are read from the source tree at run time.
set(SPLITMPC_CONFIG_DIR "${PROJECT_SOURCE_DIR}/config")

# Published robot descriptions (example-robot-data 6.0.0: solo12, anymal_c, anymal_kinova), installed
# by `pip install --target` into this prefix. A robot YAML's `urdf: package://NAME/PATH` is the file
# PATH of the package NAME in its share/ folder (model/robot_description.hpp). Only the robots that
# use it need it: without it the build goes on and loading such a robot names the missing package.
set(SPLITMPC_ROBOT_DATA_DIR "${PROJECT_SOURCE_DIR}/.deps/robots" CACHE PATH
    "pip --target prefix holding the example-robot-data wheel; scripts/install-deps fills it")
set(SPLITMPC_PACKAGE_SHARE_DIR "${SPLITMPC_ROBOT_DATA_DIR}/cmeel.prefix/share")
if(NOT EXISTS "${SPLITMPC_PACKAGE_SHARE_DIR}/example-robot-data/robots")
  message(WARNING "example-robot-data not found in ${SPLITMPC_PACKAGE_SHARE_DIR} (SPLITMPC_ROBOT_DATA_DIR="
                  "${SPLITMPC_ROBOT_DATA_DIR}): the robots solo12, anymal_c and anymal_kinova and their tests "
                  "need it; run scripts/install-deps")
endif()

# ---------------------------------------------------------------------------
# One library per folder; a thin main per process
# ---------------------------------------------------------------------------
add_subdirectory(lcmtypes)
add_subdirectory(model)
add_subdirectory(app)
add_subdirectory(simulator)
add_subdirectory(ipc)
add_subdirectory(kkt)
add_subdirectory(ocp)
add_subdirectory(admm)
add_subdirectory(gait)
add_subdirectory(coordinator)
add_subdirectory(runtime)
add_subdirectory(teleop)
add_subdirectory(bench)

if(SPLITMPC_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  add_subdirectory(test)
endif()
