add_executable(dynavoid-camera main.cpp camera_node.cpp)
target_link_libraries(dynavoid-camera PRIVATE dynavoid_runtime dynavoid_convert dynavoid_camera_core)
dynavoid_warnings(dynavoid-camera)
install(TARGETS dynavoid-camera RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
