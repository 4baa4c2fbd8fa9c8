# A controller built against an installed cdds runtime, out of cdds's tree (tests/install):
# what a downstream CMakeLists.txt needs is find_package(cdds) and cdds::policy.
#   cmake -S tests/install/consumer -B B -DCMAKE_PREFIX_PATH=PREFIX
cmake_minimum_required(VERSION 3.18)
project(cdds_consumer C CXX)
set(CDDS_WANTED_VERSION "" CACHE STRING "The version find_package(cdds) must find exactly")

find_package(cdds ${CDDS_WANTED_VERSION} CONFIG REQUIRED)
message(STATUS "cdds_consumer: cdds ${cdds_VERSION} from ${cdds_DIR}")

add_executable(consumer_c consumer.c)          # the C API, libcdds_policy.so
target_link_libraries(consumer_c PRIVATE cdds::policy m)
add_executable(consumer_c_static consumer.c)   # the C API, libcdds_policy.a
target_link_libraries(consumer_c_static PRIVATE cdds::policy_static m)
add_executable(consumer_cxx consumer.cpp)      # the C++ API, libcdds_policy.so
target_link_libraries(consumer_cxx PRIVATE cdds::policy)
set_target_properties(consumer_cxx PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
