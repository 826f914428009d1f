# dynavoid-run on smoke.yaml (oracle, then the full pipeline). dynavoid-run picks
# a free domain in 100-230 under a lock, so it runs beside the other tests.
add_executable(test_integration_run ${DYNAVOID_INTEGRATION_DIR}/test_run_smoke.cpp)
target_compile_definitions(test_integration_run PRIVATE
  DYNAVOID_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_integration_run PRIVATE dynavoid_config nlohmann_json::nlohmann_json
                                                   GTest::gtest_main)
foreach(dep dynavoid-run dynavoid-sim dynavoid-planner dynavoid-bridge dynavoid-camera
            dynavoid-egomotion dynavoid-perception)
  if(TARGET ${dep})
    add_dependencies(test_integration_run ${dep})
  endif()
endforeach()
dynavoid_warnings(test_integration_run)
gtest_discover_tests(test_integration_run DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
