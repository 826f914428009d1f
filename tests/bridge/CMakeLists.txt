add_executable(test_bridge
  test_frames.cpp
  test_time.cpp
  test_params.cpp
  test_odometry.cpp
  test_setpoint.cpp
  test_offboard.cpp)
target_link_libraries(test_bridge PRIVATE dynavoid_bridge_core GTest::gtest_main)
target_compile_definitions(test_bridge PRIVATE DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dynavoid_warnings(test_bridge)
gtest_discover_tests(test_bridge)
