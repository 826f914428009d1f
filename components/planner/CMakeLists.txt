# dynavoid_planner_core: velocity planning with forbidden pyramids and jerk-limited
# motion primitives (paper section 4, eq. 9-20, Algorithm 2). Plain C++, no DDS.
add_library(dynavoid_planner_core
  src/params.cpp
  src/kinematics.cpp
  src/forbidden_pyramid.cpp
  src/velocity_planner.cpp
  src/primitive_solver.cpp
  src/waypoint_front_end.cpp
  src/planner.cpp
  src/session.cpp)
target_include_directories(dynavoid_planner_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_planner_core
  PUBLIC dynavoid_common dynavoid_config
  PRIVATE NLopt::nlopt)
dynavoid_warnings(dynavoid_planner_core)
