add_executable(dynavoid-egomotion main.cpp egomotion_node.cpp)
target_link_libraries(dynavoid-egomotion PRIVATE dynavoid_runtime dynavoid_convert
                                                 dynavoid_egomotion_core)
dynavoid_warnings(dynavoid-egomotion)
install(TARGETS dynavoid-egomotion RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
