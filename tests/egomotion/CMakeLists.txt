add_executable(test_egomotion test_egomotion.cpp)
target_link_libraries(test_egomotion PRIVATE dynavoid_egomotion_core GTest::gtest_main)
target_compile_definitions(test_egomotion PRIVATE DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dynavoid_warnings(test_egomotion)
gtest_discover_tests(test_egomotion)

# Accuracy on the simulator (issue 7): sim render -> camera chain -> egomotion, one
# process, sim time. Needs the sim and camera cores (absent in a subset build).
if(TARGET dynavoid_sim_core AND TARGET dynavoid_camera_core)
  add_executable(test_egomotion_sim test_egomotion_sim.cpp)
  target_link_libraries(test_egomotion_sim PRIVATE dynavoid_egomotion_core dynavoid_sim_core
    dynavoid_camera_core GTest::gtest_main)
  dynavoid_warnings(test_egomotion_sim)
  gtest_discover_tests(test_egomotion_sim)
endif()
