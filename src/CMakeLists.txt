# One static library per area; each area's sources are picked up from its folder, so adding a
# file needs no edit here. Dependencies between areas follow the layering
#   core <- io (h5 wrapper: cdds_h5) <- sim <- env <- {nn <- rl} <- control <- eval <- train <- cli
# and the deployment library `cdds_policy` depends on Eigen and cdds_h5 (HDF5) only.

function(cdds_area name)
  cmake_parse_arguments(A "" "" "DEPS;EXCLUDE" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  foreach(x ${A_EXCLUDE})
    list(FILTER srcs EXCLUDE REGEX "/${x}$")
  endforeach()
  if(srcs)
    add_library(cdds_${name} STATIC ${srcs})
    target_include_directories(cdds_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(cdds_${name} PUBLIC ${A_DEPS})
  else()  # an area with headers only (or not written yet)
    add_library(cdds_${name} INTERFACE)
    target_include_directories(cdds_${name} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(cdds_${name} INTERFACE ${A_DEPS})
  endif()
endfunction()

cdds_area(core DEPS Eigen3::Eigen)
# The HDF5 wrapper (src/io/h5_file.cpp) and the files' checksums (h5_checksum.cpp, sha256.cpp,
# file_digest.cpp)
# are a library of their own, depending on HDF5 only, so that the deployment library can use
# them without yaml-cpp or anything else of the training side.
set(CDDS_H5_SOURCES h5_file.cpp h5_checksum.cpp file_digest.cpp sha256.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/h5_file.cpp)
  list(TRANSFORM CDDS_H5_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/io/ OUTPUT_VARIABLE h5_srcs)
  add_library(cdds_h5 STATIC ${h5_srcs})
  target_include_directories(cdds_h5 PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(cdds_h5 PUBLIC hdf5::hdf5)
else()
  add_library(cdds_h5 INTERFACE)
  target_link_libraries(cdds_h5 INTERFACE hdf5::hdf5)
endif()
# The deployment library: loads an exported actor.h5 and runs it; Eigen and HDF5 only. The env
# shares its footprint guard.
cdds_area(deploy DEPS Eigen3::Eigen cdds_h5)
add_library(cdds_policy ALIAS cdds_deploy)
# The runtime's programs (src/deploy/programs, and the README's C client as one), built for
# every target: the cross tests run their aarch64 builds under qemu (docs/arm64.md).
foreach(p replay resave)
  add_executable(cdds_${p} deploy/programs/${p}.cpp)
  target_link_libraries(cdds_${p} PRIVATE cdds_deploy)
endforeach()
add_executable(cdds_c_example ${PROJECT_SOURCE_DIR}/tests/deploy/c_api_example_main.c
               ${PROJECT_SOURCE_DIR}/tests/deploy/c_api_example.c)
target_link_libraries(cdds_c_example PRIVATE cdds_policy m)
set_target_properties(cdds_replay cdds_resave cdds_c_example PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(CDDS_RUNTIME_ONLY)
  return()
endif()
cdds_area(io DEPS cdds_core cdds_h5 yaml-cpp EXCLUDE ${CDDS_H5_SOURCES})
cdds_area(sim DEPS cdds_io box2d::box2d)
cdds_area(env DEPS cdds_sim cdds_deploy)
cdds_area(nn DEPS cdds_io OpenMP::OpenMP_CXX)
cdds_area(rl DEPS cdds_nn cdds_env OpenMP::OpenMP_CXX)
cdds_area(control DEPS cdds_core cdds_deploy)
cdds_area(eval DEPS cdds_control cdds_env cdds_deploy OpenMP::OpenMP_CXX)
cdds_area(train DEPS cdds_rl cdds_eval cdds_deploy OpenMP::OpenMP_CXX)

# The ROS adapter: scan mapping, joystick and watchdogs (no ROS headers, always built and
# tested), and the nodes, built only with ROS (src/ros/nodes).
cdds_area(ros DEPS cdds_deploy)
if(CDDS_WITH_ROS)
  add_library(cdds_ros_deps INTERFACE)
  target_include_directories(cdds_ros_deps SYSTEM INTERFACE ${roscpp_INCLUDE_DIRS}
                             ${rosbag_INCLUDE_DIRS} ${diagnostic_updater_INCLUDE_DIRS})
  target_link_libraries(cdds_ros_deps INTERFACE ${roscpp_LIBRARIES} ${rosbag_LIBRARIES}
                        ${CDDS_TF2_ROS_LIBRARY} ${CDDS_TF2_LIBRARY}
                        ${diagnostic_updater_LIBRARIES})
  add_executable(cdds_assist_node ros/nodes/assist_node.cpp)
  target_link_libraries(cdds_assist_node PRIVATE cdds_ros cdds_io cdds_ros_deps)
  add_executable(cdds_sim_node ros/nodes/sim_node.cpp)
  target_link_libraries(cdds_sim_node PRIVATE cdds_eval cdds_ros_deps)
  # Lockstep playing of recorded inputs to the assist node: its tests and its latency bench.
  add_library(cdds_ros_lockstep STATIC ros/nodes/lockstep.cpp)
  target_include_directories(cdds_ros_lockstep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/ros/nodes)
  target_link_libraries(cdds_ros_lockstep PUBLIC cdds_eval cdds_ros_deps)
  add_executable(cdds_ros_latency ros/nodes/latency_bench.cpp)
  target_link_libraries(cdds_ros_latency PRIVATE cdds_ros_lockstep)
  target_compile_definitions(cdds_ros_latency PRIVATE CDDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(cdds_assist_node cdds_sim_node cdds_ros_latency PROPERTIES
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# cdds drive: the session (no SDL) and its window, drawn with SDL2 when it is found.
cdds_area(drive DEPS cdds_eval cdds_control)
find_package(SDL2 QUIET)
if(SDL2_FOUND AND CDDS_DRIVE)
  target_compile_definitions(cdds_drive PRIVATE CDDS_WITH_SDL)
  target_link_libraries(cdds_drive PRIVATE SDL2::SDL2)
  message(STATUS "cdds: cdds drive on (SDL2 ${SDL2_VERSION})")
else()
  message(STATUS "cdds: cdds drive off (SDL2 not found or -DCDDS_DRIVE=OFF)")
endif()

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(cdds ${cli_srcs})
target_link_libraries(cdds PRIVATE cdds_train cdds_drive CLI11::CLI11 OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
# The git revision recorded in run directories and exported actors, found at every build
# (tools/git_revision.cmake): cdds_git_revision.h, rewritten only when it changes.
set(CDDS_REVISION_HEADER ${PROJECT_BINARY_DIR}/generated/cdds_git_revision.h)
add_custom_target(cdds_git_revision
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                          -DOUT=${CDDS_REVISION_HEADER}
                          -P ${PROJECT_SOURCE_DIR}/tools/git_revision.cmake
                  BYPRODUCTS ${CDDS_REVISION_HEADER}
                  COMMENT "git revision")
add_dependencies(cdds cdds_git_revision)
target_include_directories(cdds PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(cdds PRIVATE CDDS_INSTRUCTION_SET="${CDDS_ARCH_FLAG}"
                                        CDDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(cdds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
