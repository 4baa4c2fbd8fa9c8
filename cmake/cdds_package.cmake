# Debian packages of the install components (cmake/cdds_install.cmake, docs/install.md):
#   cd BUILD && cpack -G DEB
# makes cdds-runtime_<version>_<arch>.deb, cdds-tools_... and cdds-ros_... (those built), for
# /usr. Natively the dependencies are what dpkg-shlibdeps finds the programs and libraries link
# (libhdf5, libyaml-cpp, libbox2d, SDL2, the ROS 1 libraries); the cross build
# (tools/build_arm64.sh, runtime only) cannot ask dpkg about arm64 libraries and names them
# (tests/cross checks every library its files need against that list).
set(CPACK_PACKAGE_NAME cdds)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "cdds developers")
set(CPACK_PACKAGE_CONTACT "cdds developers <cdds@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "cooperative driving for electric wheelchairs (TD3 policy with a footprint guard)")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL ${CDDS_COMPONENTS})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)
foreach(c runtime tools ros)
  string(TOUPPER ${c} C)
  set(CPACK_DEBIAN_${C}_PACKAGE_NAME cdds-${c})
endforeach()
set(cdds_arch_note "")
if(CDDS_ARCH_FLAG)
  set(cdds_arch_note " Built with ${CDDS_ARCH_FLAG}: it needs a CPU of that level.")
endif()
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "cdds deployment runtime: libcdds_policy (C and C++ API) and cdds_replay, cdds_resave
 Loads an exported actor.h5 (checksums verified) and runs it with its observation, output
 filter, authority arbitration and footprint guard. Headers, libcdds_policy.a, the CMake
 package cdds (cdds::policy) and cdds_policy.pc are included; building against them needs
 libeigen3-dev and libhdf5-dev.${cdds_arch_note}")
set(CPACK_COMPONENT_TOOLS_DESCRIPTION
    "cdds tools: the cdds executable, the shipped policy, configs and worlds
 cdds train, eval, export, drive, scan, inspect and bench; share/cdds holds the shipped policy,
 the training configs, the worlds and the fault-suite, guard-stress and sweep scripts.${cdds_arch_note}")
set(CPACK_COMPONENT_ROS_DESCRIPTION
    "cdds ROS 1 nodes: cdds_assist_node and cdds_sim_node, with launch files
 The policy with its guard between a joystick and the motors, and the simulator as a ROS
 world: roslaunch cdds assist.launch, roslaunch cdds sim_assist.launch.${cdds_arch_note}")
# The ROS package's launch files take the shipped policy and worlds of cdds-tools.
set(CPACK_COMPONENT_ROS_DEPENDS tools)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "libeigen3-dev, libhdf5-dev, pkg-config")
set(CPACK_DEBIAN_TOOLS_PACKAGE_SUGGESTS "parallel, jq, rsync, python3-optuna")
set(CPACK_DEBIAN_ROS_PACKAGE_RECOMMENDS "ros-core")
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)  # the runtime's shlibs file (with its ldconfig)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")
if(CMAKE_CROSSCOMPILING)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  else()
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${CMAKE_SYSTEM_PROCESSOR})
  endif()
  # What the cross build's files need (glibc 2.35's hypot, GCC 11's libstdc++ GLIBCXX_3.4.29,
  # HDF5 1.10's libhdf5_serial.so.103): Debian 12 and Ubuntu 22.04 (JetPack 6) on arm64.
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS
      "libc6 (>= 2.35), libgcc-s1 (>= 3.0), libhdf5-103-1 | libhdf5-103, libstdc++6 (>= 11)")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
endif()
include(CPack)
