# libFuzzer targets (-DCDDS_FUZZ=ON, clang only; README "Tests", docs/results.md "Fuzzing").
# Each target fuzz_<name> has its seed corpus in tests/fuzz/<name>/; ctest (label fuzz) runs
# each for a few seconds from its seeds with a fixed seed (-seed=1, so that a finding in CI shows
# again on the next run), writing what it finds new into the build directory, never into the
# seeds. tools/fuzz.sh SECONDS runs them longer with random seeds. A finding (crash, hang, leak, sanitizer report, broken contract) fails
# the test and leaves crash-*/timeout-*/leak-* files in build/tests/fuzz/.
set(CDDS_FUZZ_SECONDS 5 CACHE STRING "Seconds each fuzz target runs in its ctest smoke run")

function(cdds_fuzz_target name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE CDDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  file(MAKE_DIRECTORY ${corpus})
  add_test(NAME fuzz_${name}
           COMMAND fuzz_${name} -seed=1 -max_total_time=${CDDS_FUZZ_SECONDS} -timeout=20
                   -rss_limit_mb=2048 -print_final_stats=1 ${corpus}
                   ${CMAKE_CURRENT_SOURCE_DIR}/${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # allocator_may_return_null: a corrupt HDF5 file makes libhdf5 ask malloc for sizes read from
  # it (0xc000000000000 bytes); it copes with NULL, as outside ASan, where ASan would abort.
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 120 ENVIRONMENT
                       "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp;ASAN_OPTIONS=allocator_may_return_null=1")
endfunction()

cdds_fuzz_target(config LIBS cdds_train)
cdds_fuzz_target(world LIBS cdds_sim)
cdds_fuzz_target(sweep_space LIBS cdds_core)
cdds_fuzz_target(actor_file LIBS cdds_policy)
cdds_fuzz_target(policy_act LIBS cdds_policy)
# The ROS adapter's plain-C++ parts (cdds/ros/scan_mapping.hpp, joystick.hpp; no ROS needed).
cdds_fuzz_target(scan_mapping LIBS cdds_ros)
cdds_fuzz_target(joystick LIBS cdds_ros)
