# dynavoid_perception_core: dynamic environment perception (paper sections 3.1-3.3,
# Algorithm 1): FOV overlap, DBSCAN, feature-vector matching, track point, Kalman
# filters, static/dynamic classification, static voxel map. Plain C++, no DDS.
add_library(dynavoid_perception_core
  src/params.cpp
  src/dbscan.cpp
  src/fov.cpp
  src/cluster_features.cpp
  src/tracker.cpp
  src/shape_registration.cpp
  src/static_map.cpp
  src/perception.cpp)
target_include_directories(dynavoid_perception_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_perception_core PUBLIC dynavoid_common dynavoid_config Eigen3::Eigen)
dynavoid_warnings(dynavoid_perception_core)
# The DBSCAN distance loops are written to auto-vectorise; -O3 lets GCC do it.
set_source_files_properties(src/dbscan.cpp PROPERTIES COMPILE_OPTIONS -O3)
