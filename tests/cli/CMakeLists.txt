cdds_test(cli_bench_pendulum_test LABEL cli SOURCES bench_pendulum_cli_test.cpp LIBS cdds_core)
target_include_directories(cli_bench_pendulum_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(cli_bench_pendulum_test cdds)
# `cdds inspect` and the refusal of changed files on the command line; building the test
# builds the binary.
cdds_test(cli_inspect_test LABEL cli SOURCES inspect_cli_test.cpp LIBS cdds_train)
add_dependencies(cli_inspect_test cdds)
cdds_test(cli_bench_td3_test LABEL cli SOURCES bench_td3_cli_test.cpp LIBS cdds_core)
cdds_test(cli_bench_env_test LABEL cli SOURCES bench_env_cli_test.cpp LIBS cdds_core)
target_include_directories(cli_bench_env_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_dependencies(cli_bench_env_test cdds)
