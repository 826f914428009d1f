add_executable(dynavoid-perception main.cpp)
target_link_libraries(dynavoid-perception PRIVATE dynavoid_runtime dynavoid_convert
                                                  dynavoid_perception_core)
dynavoid_warnings(dynavoid-perception)
install(TARGETS dynavoid-perception RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
