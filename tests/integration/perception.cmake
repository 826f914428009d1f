# dynavoid-perception multi-process test (a runtime::DomainLease domain).
add_executable(test_integration_perception ${DYNAVOID_INTEGRATION_DIR}/test_perception_node.cpp)
target_compile_definitions(test_integration_perception PRIVATE
  DYNAVOID_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  DYNAVOID_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
target_link_libraries(test_integration_perception PRIVATE dynavoid_runtime Eigen3::Eigen GTest::gtest_main)
if(TARGET dynavoid-perception)
  add_dependencies(test_integration_perception dynavoid-perception)
endif()
dynavoid_warnings(test_integration_perception)
gtest_discover_tests(test_integration_perception DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
