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

# The paper's planner test in one process (sim + bridge + planner cores, no DDS).
if(TARGET dynavoid_sim_core AND TARGET dynavoid_bridge_core AND TARGET dynavoid_evaluator_core)
  add_executable(planner_sim_loop sim_loop.cpp)
  target_link_libraries(planner_sim_loop PRIVATE dynavoid_planner_core dynavoid_sim_core
                        dynavoid_bridge_core dynavoid_evaluator_core yaml-cpp)
  target_compile_definitions(planner_sim_loop PRIVATE DYNAVOID_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  dynavoid_warnings(planner_sim_loop)
endif()
