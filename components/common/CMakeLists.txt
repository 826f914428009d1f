# Header-only plain types shared by the component cores.
add_library(dynavoid_common INTERFACE)
target_include_directories(dynavoid_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_common INTERFACE Eigen3::Eigen)
