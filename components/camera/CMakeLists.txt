# dynavoid_camera_core: depth frame -> filtered XYZRGB cloud (paper 5.1). No DDS.
add_library(dynavoid_camera_core
  src/params.cpp
  src/frame.cpp
  src/filters.cpp
  src/frame_processor.cpp)
target_include_directories(dynavoid_camera_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_camera_core PUBLIC dynavoid_common dynavoid_config Eigen3::Eigen)
dynavoid_warnings(dynavoid_camera_core)
