add_executable(test_perception
  test_params.cpp
  test_dbscan.cpp
  test_fov_kalman.cpp
  test_tracking.cpp
  test_estimator.cpp
  test_shape_registration.cpp)
target_link_libraries(test_perception PRIVATE dynavoid_perception_core GTest::gtest_main)
target_compile_definitions(test_perception PRIVATE
  DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dynavoid_warnings(test_perception)
gtest_discover_tests(test_perception)
