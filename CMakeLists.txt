cmake_minimum_required(VERSION 3.18)
project(cdds VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CDDS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# libFuzzer targets (tests/fuzz/), built with clang:
#   cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCDDS_FUZZ=ON
# Everything is then instrumented for coverage, ASan and UBSan; ctest -L fuzz runs each target
# for a few seconds. With CDDS_BUILD_TESTS=OFF only the fuzz targets are added to ctest.
option(CDDS_FUZZ "Build the libFuzzer targets of tests/fuzz (clang), with ASan and UBSan" OFF)
# The instruction set the build targets. Trained weights depend on it: Eigen picks its matrix
# kernels by vector width, and sums taken in another order round differently. Every CPU of one
# level runs the same instructions, and so should train the same weights bit for bit; the
# default is therefore a level, not the build machine:
#   default    x86-64-v3 (AVX2, FMA) on an x86-64 CPU that has it, else no flag
#   x86-64-v3  (or any -march value) that level, unchecked
#   native     the build machine's own (may be faster, with AVX-512, but its runs then train
#              other weights on other CPUs)
#   none       no -march flag
set(CDDS_ARCH "default" CACHE STRING "Instruction set: default, native, none or a -march value")
option(CDDS_BUILD_TESTS "Build the test suite" ON)
# Only the deployment runtime (cdds_policy: Eigen and HDF5) and its programs cdds_replay,
# cdds_resave and cdds_c_example; no box2d, yaml-cpp, OpenMP, CLI11, ROS, SDL2 nor tests. The
# cross build (tools/build_arm64.sh, docs/arm64.md) uses it.
option(CDDS_RUNTIME_ONLY "Build only the deployment runtime and its programs" OFF)
option(CDDS_DRIVE "Build cdds drive's window (SDL2) when SDL2 is found" ON)

set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra)
set(CDDS_ARCH_FLAG "")
if(CDDS_ARCH STREQUAL "default")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
    include(CheckCSourceRuns)
    check_c_source_runs("int main(void) { __builtin_cpu_init();
      return __builtin_cpu_supports(\"x86-64-v3\") ? 0 : 1; }" CDDS_CPU_HAS_X86_64_V3)
    if(CDDS_CPU_HAS_X86_64_V3)
      set(CDDS_ARCH_FLAG "-march=x86-64-v3")
    else()
      message(STATUS "cdds: this CPU lacks x86-64-v3 (AVX2, FMA); building for baseline x86-64, "
                     "whose trained weights differ from an x86-64-v3 build's")
    endif()
  endif()
elseif(NOT CDDS_ARCH STREQUAL "none")
  set(CDDS_ARCH_FLAG "-march=${CDDS_ARCH}")
endif()
if(CDDS_ARCH_FLAG)
  add_compile_options(${CDDS_ARCH_FLAG})
endif()
message(STATUS "cdds: instruction set ${CDDS_ARCH} (${CDDS_ARCH_FLAG})")
# Every sanitizer report is fatal (UBSan would otherwise print and carry on), so that a test
# with a finding fails.
if(CDDS_SANITIZE OR CDDS_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# The sanitizer tier at -O1 (what ASan's documentation suggests): it compiles in about half
# the time of -O3, and its unit tests are short.
if(CDDS_SANITIZE AND NOT CDDS_FUZZ)
  add_compile_options(-O1)
endif()
if(CDDS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CDDS_FUZZ needs clang (libFuzzer): -DCMAKE_C_COMPILER=clang "
                        "-DCMAKE_CXX_COMPILER=clang++ (Debian: clang, libclang-rt-14-dev, libomp-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link -g)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(CMAKE_CROSSCOMPILING)
  # FindHDF5 asks the h5cc wrapper, and the one on PATH is the host's: the target's library and
  # headers are looked up in the sysroot instead (cmake/aarch64-linux-gnu.cmake).
  find_path(CDDS_HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial REQUIRED)
  find_library(CDDS_HDF5_LIBRARY NAMES hdf5_serial hdf5 REQUIRED)
  add_library(hdf5::hdf5 UNKNOWN IMPORTED)
  set_target_properties(hdf5::hdf5 PROPERTIES IMPORTED_LOCATION ${CDDS_HDF5_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${CDDS_HDF5_INCLUDE_DIR})
  message(STATUS "cdds: HDF5 of the target: ${CDDS_HDF5_LIBRARY}")
else()
  find_package(HDF5 REQUIRED COMPONENTS C)
endif()
if(CDDS_RUNTIME_ONLY)
  message(STATUS "cdds: the deployment runtime and its programs only (-DCDDS_RUNTIME_ONLY=ON)")
  add_subdirectory(src)
  include(cmake/cdds_install.cmake)  # install rules and packages (docs/install.md)
  return()
endif()
find_package(box2d REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED)
find_package(CLI11 REQUIRED)

# ROS 1 (Debian 12's roscpp 1.15): the nodes of src/ros/nodes and their tests (docs/ros.md).
# Nothing else depends on ROS; without it the rest builds and tests as before.
option(CDDS_ROS "Build the ROS nodes when ROS 1 is found" ON)
set(CDDS_WITH_ROS OFF)
if(CDDS_ROS)
  # Debian's ROS CMake files run Python helpers that import Debian's python3 packages; a
  # python3 earlier on PATH (pyenv, a venv) lacks them.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(roscpp QUIET)
  find_package(rosbag QUIET)
  find_package(diagnostic_updater QUIET)
  # tf2_ros's CMake file needs catkin, which Debian does not ship: its libraries directly.
  find_library(CDDS_TF2_ROS_LIBRARY tf2_ros)
  find_library(CDDS_TF2_LIBRARY tf2)
  find_path(CDDS_ROS_MSGS_INCLUDE sensor_msgs/LaserScan.h)
  find_path(CDDS_TF2_ROS_INCLUDE tf2_ros/transform_listener.h)
  find_path(CDDS_VIS_MSGS_INCLUDE visualization_msgs/MarkerArray.h)
  if(roscpp_FOUND AND rosbag_FOUND AND diagnostic_updater_FOUND AND CDDS_TF2_ROS_LIBRARY
     AND CDDS_TF2_LIBRARY AND CDDS_ROS_MSGS_INCLUDE AND CDDS_TF2_ROS_INCLUDE
     AND CDDS_VIS_MSGS_INCLUDE)
    set(CDDS_WITH_ROS ON)
    message(STATUS "cdds: ROS nodes on (roscpp ${roscpp_VERSION})")
  else()
    message(STATUS "cdds: ROS nodes off: ROS 1 not found (tools/install-deps.sh installs it)")
  endif()
else()
  message(STATUS "cdds: ROS nodes off (-DCDDS_ROS=OFF)")
endif()

add_subdirectory(src)
include(cmake/cdds_install.cmake)  # install rules and packages (docs/install.md)

if(CDDS_BUILD_TESTS OR CDDS_FUZZ)
  enable_testing()
endif()
if(CDDS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(CDDS_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
