add_executable(dynavoid-bridge main.cpp bridge_node.cpp)
target_link_libraries(dynavoid-bridge PRIVATE dynavoid_runtime dynavoid_convert dynavoid_bridge_core)
dynavoid_warnings(dynavoid-bridge)
install(TARGETS dynavoid-bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
