add_executable(dynavoid-spy main.cpp)
target_link_libraries(dynavoid-spy PRIVATE dynavoid_runtime)
dynavoid_warnings(dynavoid-spy)
install(TARGETS dynavoid-spy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
