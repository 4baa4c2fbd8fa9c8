# The install components and the Debian packages (cmake/cdds_install.cmake, docs/install.md),
# label install: shell scripts, as the sweep tests are, each in a temporary directory of its
# own, removed at its end. They install and package this build directory (which ctest runs
# after building everything) and build tests/install/consumer against the result.
set(cdds_install_env CDDS_BUILD_DIR=${PROJECT_BINARY_DIR} CDDS_VERSION=${PROJECT_VERSION}
    CDDS_INSTALL_LIBDIR=${CMAKE_INSTALL_LIBDIR} CDDS_WITH_ROS=${CDDS_WITH_ROS})
foreach(name install_prefix_test install_deb_test)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${name}.sh)
  set_tests_properties(${name} PROPERTIES LABELS install TIMEOUT 600
                       ENVIRONMENT "${cdds_install_env}")
endforeach()
