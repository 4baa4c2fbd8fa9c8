cdds_test(deploy_actor_model_test LABEL unit SOURCES actor_model_test.cpp
          LIBS cdds_deploy cdds_core)
cdds_test(deploy_policy_test LABEL unit SOURCES policy_test.cpp LIBS cdds_deploy cdds_core)
cdds_test(deploy_footprint_guard_test LABEL unit SOURCES footprint_guard_test.cpp LIBS cdds_deploy)
cdds_test(deploy_free_space_test LABEL unit SOURCES free_space_test.cpp LIBS cdds_deploy)
# The footprint guard's parts, each alone (footprint_guard.hpp lists them).
foreach(part motor_model guard_odometry scan_returns point_memory predicted_path clearance
        seen_space command_choice)
  cdds_test(deploy_${part}_test LABEL unit SOURCES ${part}_test.cpp LIBS cdds_deploy)
endforeach()
# The C client is compiled as C; the test links the deployment library alone.
cdds_test(deploy_c_api_test LABEL unit SOURCES c_api_test.cpp c_api_example.c LIBS cdds_policy)
target_include_directories(deploy_c_api_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# `cdds bench inference` end to end; building the test builds the binary.
cdds_test(deploy_bench_inference_cli_test LABEL cli SOURCES bench_inference_cli_test.cpp
          LIBS cdds_deploy cdds_core)
add_dependencies(deploy_bench_inference_cli_test cdds)
# Checksums of actor.h5: corrupted copies refused by load_actor and the C API.
cdds_test(deploy_actor_checksum_test LABEL unit SOURCES actor_checksum_test.cpp
          LIBS cdds_policy cdds_core)
# Recordings of a policy's calls (cdds eval --record-inputs, cdds_replay).
cdds_test(deploy_recording_test LABEL unit SOURCES recording_test.cpp LIBS cdds_deploy cdds_core)
# The whole-file digest of actor.h5 (its HDF5 user block), checked before HDF5 reads the file;
# the fuzzer's HDF5 heap overflow (data/) refused (under ASan in tools/test_sanitize.sh).
cdds_test(deploy_file_digest_test LABEL unit SOURCES file_digest_test.cpp
          LIBS cdds_policy cdds_core)
