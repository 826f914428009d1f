# dynavoid_egomotion_core: camera cloud -> world cloud, ego-motion compensated (paper 3.3). No DDS.
add_library(dynavoid_egomotion_core
  src/params.cpp
  src/egomotion.cpp)
target_include_directories(dynavoid_egomotion_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_egomotion_core PUBLIC dynavoid_common dynavoid_config Eigen3::Eigen)
dynavoid_warnings(dynavoid_egomotion_core)
