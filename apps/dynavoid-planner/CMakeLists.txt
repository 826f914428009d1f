add_executable(dynavoid-planner main.cpp)
target_link_libraries(dynavoid-planner PRIVATE dynavoid_runtime dynavoid_convert dynavoid_planner_core)
dynavoid_warnings(dynavoid-planner)
install(TARGETS dynavoid-planner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
