add_executable(test_sim
  test_geometry.cpp
  test_frames.cpp
  test_scenario.cpp
  test_params.cpp
  test_camera.cpp
  test_world.cpp
  test_vehicle.cpp
  test_commander.cpp)
target_link_libraries(test_sim PRIVATE dynavoid_sim_core GTest::gtest_main)
target_compile_definitions(test_sim PRIVATE DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dynavoid_warnings(test_sim)
gtest_discover_tests(test_sim)
