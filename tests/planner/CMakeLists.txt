add_executable(test_planner
  test_params.cpp
  test_pyramid.cpp
  test_kinematics.cpp
  test_velocity.cpp
  test_primitive.cpp
  test_planner.cpp
  test_closed_loop.cpp)
target_link_libraries(test_planner PRIVATE dynavoid_planner_core GTest::gtest_main)
dynavoid_warnings(test_planner)
gtest_discover_tests(test_planner)
target_compile_definitions(test_planner PRIVATE DYNAVOID_PLANNER_YAML="${PROJECT_SOURCE_DIR}/config/planner.yaml")
