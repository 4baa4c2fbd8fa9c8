# The cross tier (label cross, docs/arm64.md): the runtime cross-built for aarch64 and run under
# qemu-aarch64 against this (x86-64) build. Two setup tests of the fixture `cross`: the cross
# build into arm64/ of this build directory (tools/build_arm64.sh), and recordings of an
# evaluation of the shipped policy (cdds eval --record-inputs). Without the cross toolchain or
# the sysroot (tools/install-deps.sh provides both) the build fails, and every test of the tier
# with it.
execute_process(COMMAND ${PROJECT_SOURCE_DIR}/tools/arm64_sysroot.sh --path
                OUTPUT_VARIABLE CDDS_ARM64_SYSROOT OUTPUT_STRIP_TRAILING_WHITESPACE)
set(CDDS_ARM64_BUILD ${PROJECT_BINARY_DIR}/arm64)
set(CDDS_CROSS_INPUTS ${PROJECT_BINARY_DIR}/cross-inputs)

add_test(NAME cross_build COMMAND ${PROJECT_SOURCE_DIR}/tools/build_arm64.sh ${CDDS_ARM64_BUILD})
# Every scenario of worlds/eval once (three with doors); the door-width sweep at one width only
# (sweep runs are not recorded).
add_test(NAME cross_record
         COMMAND ${CMAKE_COMMAND} -E chdir ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:cdds> eval --controllers cdds --suite worlds/eval --runs 1
                 --widths 0.9:0.9:0.1 --threads 2 --out ${CDDS_CROSS_INPUTS}/eval
                 --record-inputs ${CDDS_CROSS_INPUTS}/recordings)
set_tests_properties(cross_build cross_record PROPERTIES LABELS cross FIXTURES_SETUP cross
                     TIMEOUT 900)

cdds_test(cross_arm64_test LABEL cross TIMEOUT 600 FIXTURE cross SOURCES arm64_test.cpp
          LIBS cdds_deploy)
target_compile_definitions(cross_arm64_test PRIVATE
    CDDS_ARM64_SYSROOT="${CDDS_ARM64_SYSROOT}" CDDS_ARM64_BUILD="${CDDS_ARM64_BUILD}"
    CDDS_CROSS_INPUTS="${CDDS_CROSS_INPUTS}" CDDS_NATIVE_BUILD="${PROJECT_BINARY_DIR}")
add_dependencies(cross_arm64_test cdds cdds_replay cdds_resave cdds_c_example)

# After the cross build, a native configure and build (of the runtime, in a directory of its
# own) still finds the host's HDF5 and makes x86-64 programs that run.
add_test(NAME cross_native_after_cross
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/native_after_cross_test.sh ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/native-after-cross)
set_tests_properties(cross_native_after_cross PROPERTIES LABELS cross FIXTURES_REQUIRED cross
                     TIMEOUT 900)

# The arm64 runtime package (cpack in the cross build), unpacked into a scratch root, and a
# downstream project cross-built against it and run under qemu (docs/arm64.md, "Package").
add_test(NAME cross_install_arm64
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_arm64_test.sh ${PROJECT_SOURCE_DIR}
                 ${CDDS_ARM64_BUILD} ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
set_tests_properties(cross_install_arm64 PROPERTIES LABELS cross FIXTURES_REQUIRED cross
                     TIMEOUT 600)
