# Installing cdds and packaging it (issue 39, docs/install.md): `cmake --install B [--prefix P]
# [--component runtime|tools|ros]` and `cpack -G DEB` in the build directory. Three components:
#   runtime  libcdds_policy (shared and static), the headers of the C and C++ deployment API,
#            the CMake package `cdds` (cdds::policy, cdds::policy_static), cdds_policy.pc, and
#            the programs cdds_replay and cdds_resave;
#   tools    the cdds executable, share/cdds/{policies,configs,worlds} and the tools scripts
#            that run on an installed cdds (share/cdds/tools);
#   ros      cdds_assist_node and cdds_sim_node (lib/cdds, where catkin puts a package's
#            nodes), share/cdds/{package.xml,launch}: `roslaunch cdds ...` with the prefix on
#            ROS_PACKAGE_PATH.
# The version is project(VERSION) of the top-level CMakeLists.txt, and only there.
# Included by the top-level CMakeLists.txt after src/; the runtime-only build (the cross build)
# has the runtime component alone.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# --- runtime -------------------------------------------------------------------------------
# The static library is the objects of cdds_deploy and cdds_h5 themselves (the code every test
# runs), in one archive; the shared one is the same sources compiled again as position-
# independent code. Both are named cdds_policy and built with the rest.
get_target_property(cdds_policy_sources cdds_deploy SOURCES)
get_target_property(cdds_h5_sources cdds_h5 SOURCES)
add_library(cdds_policy_shared SHARED ${cdds_policy_sources} ${cdds_h5_sources})
add_library(cdds_policy_static STATIC $<TARGET_OBJECTS:cdds_deploy> $<TARGET_OBJECTS:cdds_h5>)
foreach(t cdds_policy_shared cdds_policy_static)
  target_include_directories(${t} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PUBLIC Eigen3::Eigen PRIVATE hdf5::hdf5)
  set_target_properties(${t} PROPERTIES OUTPUT_NAME cdds_policy LINKER_LANGUAGE CXX
                        ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
endforeach()
set_target_properties(cdds_policy_shared PROPERTIES EXPORT_NAME policy
                      VERSION ${PROJECT_VERSION}
                      SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
set_target_properties(cdds_policy_static PROPERTIES EXPORT_NAME policy_static)
# A C program linking the static archive needs the C++ runtime (the shared library names it).
target_link_libraries(cdds_policy_static INTERFACE $<LINK_ONLY:stdc++> $<LINK_ONLY:m>)
# The C++ API's classes hold Eigen matrices, whose allocation depends on Eigen's alignment,
# which depends on the instruction set (32 bytes with AVX: x86-64-v3; 16 without): a consumer
# built without the library's -march would free what the library allocated otherwise. Eigen's
# own remedy: consumers get EIGEN_MAX_ALIGN_BYTES as the library was built with it (what its
# headers choose for CDDS_ARCH_FLAG; defining it to that value changes nothing in the library).
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "${CDDS_ARCH_FLAG}")
get_target_property(CMAKE_REQUIRED_INCLUDES Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(CMAKE_REQUIRED_QUIET ON)
foreach(n 64 32 16 0)
  check_cxx_source_compiles("#include <Eigen/Core>
    static_assert(EIGEN_MAX_ALIGN_BYTES == ${n}, \"\");
    int main() { return 0; }" CDDS_EIGEN_MAX_ALIGN_BYTES_${n})
  if(CDDS_EIGEN_MAX_ALIGN_BYTES_${n})
    set(CDDS_EIGEN_MAX_ALIGN_BYTES ${n})
    break()
  endif()
endforeach()
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_INCLUDES)
if(NOT DEFINED CDDS_EIGEN_MAX_ALIGN_BYTES)
  message(FATAL_ERROR "cdds: cannot tell Eigen's EIGEN_MAX_ALIGN_BYTES for '${CDDS_ARCH_FLAG}'")
endif()
message(STATUS "cdds: the installed C++ API has EIGEN_MAX_ALIGN_BYTES=${CDDS_EIGEN_MAX_ALIGN_BYTES}")
foreach(t cdds_policy_shared cdds_policy_static)
  target_compile_definitions(${t} INTERFACE
                             $<INSTALL_INTERFACE:EIGEN_MAX_ALIGN_BYTES=${CDDS_EIGEN_MAX_ALIGN_BYTES}>)
endforeach()

# The public headers: every header of include/cdds/deploy (the C API, the C++ API and the
# guard's parts it is made of), and every cdds header they include, followed to the end
# (cdds/core/error.hpp): a new part or a new include is installed without an edit here, and
# nothing of the trainer is unless the deployment API includes it.
file(GLOB cdds_public_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/cdds/deploy/*.h
     ${PROJECT_SOURCE_DIR}/include/cdds/deploy/*.hpp)
set(cdds_header_queue ${cdds_public_headers})
while(cdds_header_queue)
  list(POP_FRONT cdds_header_queue header)
  file(STRINGS ${header} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"cdds/[^\"]+\"")
  foreach(line ${includes})
    string(REGEX REPLACE ".*\"(cdds/[^\"]+)\".*" "\\1" name "${line}")
    set(path ${PROJECT_SOURCE_DIR}/include/${name})
    if(NOT path IN_LIST cdds_public_headers)
      if(NOT EXISTS ${path})
        message(FATAL_ERROR "cdds: ${header} includes ${name}, which is not in include/")
      endif()
      list(APPEND cdds_public_headers ${path})
      list(APPEND cdds_header_queue ${path})
    endif()
  endforeach()
endwhile()
foreach(header ${cdds_public_headers})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/include ${header})
  get_filename_component(dir ${rel} DIRECTORY)
  install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir} COMPONENT runtime)
endforeach()

install(TARGETS cdds_policy_shared cdds_policy_static EXPORT cdds-targets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
                NAMELINK_COMPONENT runtime
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS cdds_replay cdds_resave RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        COMPONENT runtime)
set(CDDS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cdds)
install(EXPORT cdds-targets NAMESPACE cdds:: DESTINATION ${CDDS_CMAKE_DIR} COMPONENT runtime)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cdds-config.cmake.in
                              ${PROJECT_BINARY_DIR}/cdds-config.cmake
                              INSTALL_DESTINATION ${CDDS_CMAKE_DIR})
# 0.x: another minor version may change the API (and the shared library's SONAME with it).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cdds-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cdds-config.cmake ${PROJECT_BINARY_DIR}/cdds-config-version.cmake
        DESTINATION ${CDDS_CMAKE_DIR} COMPONENT runtime)
# pkg-config: the prefix is found from the .pc file's own place, so that the installed tree can
# move (a package unpacked with dpkg -x, a copied prefix).
file(RELATIVE_PATH CDDS_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" CDDS_PC_TO_PREFIX "${CDDS_PC_TO_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/cdds_policy.pc.in ${PROJECT_BINARY_DIR}/cdds_policy.pc
               @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/cdds_policy.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT runtime)

set(CDDS_COMPONENTS runtime)

# --- tools ---------------------------------------------------------------------------------
if(TARGET cdds)
  # cdds --version; and data_path() finds share/cdds from bin/ of an installed cdds.
  file(RELATIVE_PATH cdds_bin_to_data /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_DATADIR}/cdds)
  target_compile_definitions(cdds PRIVATE CDDS_VERSION="${PROJECT_VERSION}"
                                          CDDS_BIN_TO_DATA="${cdds_bin_to_data}")
  install(TARGETS cdds RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
  set(CDDS_DATA_DIR ${CMAKE_INSTALL_DATADIR}/cdds)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/policies ${PROJECT_SOURCE_DIR}/configs
          ${PROJECT_SOURCE_DIR}/worlds DESTINATION ${CDDS_DATA_DIR} COMPONENT tools)
  # The scripts that run on an installed cdds: share/cdds/tools/ is to share/cdds/ what tools/
  # is to the checkout (so they find worlds/, policies/ and configs/ as in it), and they take
  # PREFIX/bin/cdds where the checkout has no CMakeLists.txt. Not installed: what builds,
  # tests or benchmarks a checkout (build*.sh, test*.sh, fuzz.sh, run.sh, install-deps.sh,
  # arm64_sysroot.sh, bench_*, count_arm64.py).
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/fault_suite.sh
          ${PROJECT_SOURCE_DIR}/tools/guard_stress.sh ${PROJECT_SOURCE_DIR}/tools/select_actor.sh
          ${PROJECT_SOURCE_DIR}/tools/sweep.sh ${PROJECT_SOURCE_DIR}/tools/sweep_slurm.sh
          ${PROJECT_SOURCE_DIR}/tools/sweep_eval.sh ${PROJECT_SOURCE_DIR}/tools/sweep_report.sh
          DESTINATION ${CDDS_DATA_DIR}/tools COMPONENT tools)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/sweep/ DESTINATION ${CDDS_DATA_DIR}/tools/sweep
          COMPONENT tools USE_SOURCE_PERMISSIONS PATTERN __pycache__ EXCLUDE)
  install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}
          COMPONENT tools)
  list(APPEND CDDS_COMPONENTS tools)
endif()

# --- ros -----------------------------------------------------------------------------------
if(TARGET cdds_assist_node AND TARGET cdds_sim_node)
  # lib/cdds/ (not the multiarch libdir): where catkin puts a package's nodes, and where
  # Debian's roslaunch looks under /usr. For any other prefix share/cdds/lib links to it, and
  # roslaunch finds the nodes by walking the package's folder.
  install(TARGETS cdds_assist_node cdds_sim_node RUNTIME DESTINATION lib/cdds COMPONENT ros)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/launch DESTINATION ${CMAKE_INSTALL_DATADIR}/cdds
          COMPONENT ros)
  # package.xml with the project's version (tests/install checks that the checkout's says the
  # same).
  file(READ ${PROJECT_SOURCE_DIR}/package.xml cdds_package_xml)
  string(REGEX REPLACE "<version>[^<]*</version>" "<version>${PROJECT_VERSION}</version>"
         cdds_package_xml "${cdds_package_xml}")
  file(WRITE ${PROJECT_BINARY_DIR}/ros/package.xml "${cdds_package_xml}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/package.xml)
  install(FILES ${PROJECT_BINARY_DIR}/ros/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/cdds
          COMPONENT ros)
  file(RELATIVE_PATH cdds_share_to_nodes /${CMAKE_INSTALL_DATADIR}/cdds /lib/cdds)
  install(CODE "file(CREATE_LINK ${cdds_share_to_nodes}
    \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/cdds/lib\" SYMBOLIC)
    message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/cdds/lib -> ${cdds_share_to_nodes}\")"
    COMPONENT ros)
  list(APPEND CDDS_COMPONENTS ros)
endif()

include(${CMAKE_CURRENT_LIST_DIR}/cdds_package.cmake)
