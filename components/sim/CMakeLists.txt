# dynavoid_sim_core: the simulator's core (world, ray-casting RGB-D camera, PX4
# stand-in vehicle and commander, ground truth, oracle). No DDS: the dynavoid-sim
# node wraps it.
add_library(dynavoid_sim_core
  src/geometry.cpp
  src/scenario.cpp
  src/params.cpp
  src/world.cpp
  src/camera.cpp
  src/vehicle.cpp
  src/commander.cpp
  src/simulator.cpp)
target_include_directories(dynavoid_sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_sim_core PUBLIC dynavoid_common dynavoid_config Eigen3::Eigen)
find_package(Threads REQUIRED)
target_link_libraries(dynavoid_sim_core PRIVATE Threads::Threads)
dynavoid_warnings(dynavoid_sim_core)
