# dynavoid-camera + dynavoid-egomotion multi-process test (domain 44).
add_executable(test_integration_camego ${DYNAVOID_INTEGRATION_DIR}/test_camego.cpp)
target_compile_definitions(test_integration_camego PRIVATE
  DYNAVOID_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  DYNAVOID_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
target_link_libraries(test_integration_camego PRIVATE dynavoid_runtime Eigen3::Eigen GTest::gtest_main)
if(TARGET dynavoid-camera AND TARGET dynavoid-egomotion)
  add_dependencies(test_integration_camego dynavoid-camera dynavoid-egomotion)
endif()
dynavoid_warnings(test_integration_camego)
gtest_discover_tests(test_integration_camego DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)
if(TARGET dynavoid-sim)
  add_dependencies(test_integration_camego dynavoid-sim)
endif()
