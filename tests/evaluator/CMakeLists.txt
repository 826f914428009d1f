add_executable(test_evaluator
  test_params.cpp
  test_hungarian.cpp
  test_clear_mot.cpp
  test_flight_metrics.cpp
  test_stats.cpp
  test_report.cpp)
target_link_libraries(test_evaluator PRIVATE dynavoid_evaluator_core nlohmann_json::nlohmann_json
                      GTest::gtest_main)
dynavoid_warnings(test_evaluator)
gtest_discover_tests(test_evaluator)
