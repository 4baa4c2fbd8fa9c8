# Tests mirror src/: tests/<area>/*_test.cpp. Tiers are ctest labels:
#   unit     fast, many; `ctest -L unit` runs in seconds
#   cli      the `cdds` binary end to end on tiny inputs
#   learning seeded short training runs
#   cross    the runtime cross-built for aarch64, run under qemu (tests/cross, docs/arm64.md)
#   install  cmake --install, a downstream project, the .deb packages (tests/install, docs/install.md)
include(GoogleTest)

# cdds_test(<name> LABEL <tier> SOURCES ... LIBS ... [TIMEOUT s] [FIXTURE name])
# FIXTURE: every test of the executable requires that ctest fixture (FIXTURES_REQUIRED).
function(cdds_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT;FIXTURE" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE CDDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             CDDS_BINARY="$<TARGET_FILE:cdds>")
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  set(fixture)
  if(T_FIXTURE)
    set(fixture FIXTURES_REQUIRED ${T_FIXTURE})
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} ${fixture}
                       DISCOVERY_TIMEOUT 30)
  if(T_LABEL STREQUAL "unit")
    set_property(GLOBAL APPEND PROPERTY CDDS_UNIT_TESTS ${name})
  endif()
endfunction()

# Each area's tests: every *_test.cpp in tests/<area>/ becomes one executable in the unit tier,
# unless the area's own CMakeLists.txt declares it otherwise.
foreach(area core io sim env nn rl control eval train deploy ros drive cli sweep cross install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# `cmake --build B --target cdds_unit_tests`: only what `ctest -L unit` runs (tools/test_sanitize.sh).
get_property(unit_tests GLOBAL PROPERTY CDDS_UNIT_TESTS)
add_custom_target(cdds_unit_tests)
add_dependencies(cdds_unit_tests ${unit_tests})
