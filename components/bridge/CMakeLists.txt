# dynavoid_bridge_core: PX4 <-> dynavoid conversions, setpoint generation and the
# offboard state machine. Plain C++ (no DDS): the node converts to/from px4_msgs.
add_library(dynavoid_bridge_core
  src/frames.cpp
  src/px4_time.cpp
  src/params.cpp
  src/odometry.cpp
  src/setpoint.cpp
  src/offboard.cpp
  src/topics.cpp)
target_include_directories(dynavoid_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_bridge_core PUBLIC dynavoid_common dynavoid_config Eigen3::Eigen)
dynavoid_warnings(dynavoid_bridge_core)
