# Header-only plain types shared by the component cores.
add_library(dynavoid_common INTERFACE)
target_include_directories(dynavoid_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_common INTERFACE Eigen3::Eigen)

# IDL <-> core type conversions, for the nodes (links the generated types).
add_library(dynavoid_convert src/convert.cpp)
target_link_libraries(dynavoid_convert PUBLIC dynavoid_common dynavoid_msgs)
dynavoid_warnings(dynavoid_convert)
