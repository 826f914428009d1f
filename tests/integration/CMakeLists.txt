# Multi-process tests: real processes on private DDS domains, so ctest can run them
# in parallel. Fixed ids: 41 pubsub, 46 binaries; every other test case takes a
# runtime::DomainLease (a free id in 100-230 under a lock file), as dynavoid-run does.
add_executable(pubsub_probe pubsub_probe.cpp)
target_link_libraries(pubsub_probe PRIVATE dynavoid_runtime)
dynavoid_warnings(pubsub_probe)

add_executable(test_integration_pubsub test_pubsub.cpp)
target_compile_definitions(test_integration_pubsub PRIVATE DYNAVOID_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
target_link_libraries(test_integration_pubsub PRIVATE dynavoid_config GTest::gtest_main)
add_dependencies(test_integration_pubsub pubsub_probe)
dynavoid_warnings(test_integration_pubsub)
gtest_discover_tests(test_integration_pubsub DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)

# Each node's multi-process test adds itself in tests/integration/<name>.cmake.
set(DYNAVOID_INTEGRATION_DIR ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB DYNAVOID_INTEGRATION_CMAKE ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f IN LISTS DYNAVOID_INTEGRATION_CMAKE)
  include(${f})
endforeach()
