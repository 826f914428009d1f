# dynavoid-bridge multi-process tests (domain 43). Included by tests/integration/CMakeLists.txt.
if(TARGET dynavoid-bridge)
  add_executable(test_bridge_px4 ${DYNAVOID_INTEGRATION_DIR}/test_bridge_px4.cpp)
  target_compile_definitions(test_bridge_px4 PRIVATE
    DYNAVOID_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_bridge_px4 PRIVATE dynavoid_runtime GTest::gtest_main)
  add_dependencies(test_bridge_px4 dynavoid-bridge)
  dynavoid_warnings(test_bridge_px4)
  # RUN_SERIAL: every test here uses domain 43.
  gtest_discover_tests(test_bridge_px4 DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()

# The bridge against the simulator (needs dynavoid-sim).
if(TARGET dynavoid-bridge AND TARGET dynavoid-sim)
  add_executable(test_bridge_sim ${DYNAVOID_INTEGRATION_DIR}/test_bridge_sim.cpp)
  target_compile_definitions(test_bridge_sim PRIVATE
    DYNAVOID_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_bridge_sim PRIVATE dynavoid_runtime dynavoid_convert GTest::gtest_main)
  add_dependencies(test_bridge_sim dynavoid-bridge dynavoid-sim)
  dynavoid_warnings(test_bridge_sim)
  gtest_discover_tests(test_bridge_sim DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
endif()
