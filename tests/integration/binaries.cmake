# --help, unknown config keys and bad usage for every binary (domain 46).
add_executable(test_integration_binaries ${DYNAVOID_INTEGRATION_DIR}/test_binaries.cpp)
target_compile_definitions(test_integration_binaries PRIVATE
  DYNAVOID_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_integration_binaries PRIVATE dynavoid_config GTest::gtest_main)
foreach(dep dynavoid-run dynavoid-sim dynavoid-planner dynavoid-bridge dynavoid-camera
            dynavoid-egomotion dynavoid-perception)
  if(TARGET ${dep})
    add_dependencies(test_integration_binaries ${dep})
  endif()
endforeach()
dynavoid_warnings(test_integration_binaries)
gtest_discover_tests(test_integration_binaries DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
