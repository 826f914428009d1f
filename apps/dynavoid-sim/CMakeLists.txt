add_executable(dynavoid-sim main.cpp)
target_link_libraries(dynavoid-sim PRIVATE dynavoid_runtime dynavoid_convert dynavoid_sim_core)
dynavoid_warnings(dynavoid-sim)
install(TARGETS dynavoid-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
