add_executable(dynavoid-run main.cpp)
target_link_libraries(dynavoid-run PRIVATE dynavoid_runtime dynavoid_convert dynavoid_evaluator_core
                                           dynavoid_sim_core)
target_compile_definitions(dynavoid-run PRIVATE
  DYNAVOID_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
  DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
dynavoid_warnings(dynavoid-run)
install(TARGETS dynavoid-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
