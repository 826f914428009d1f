# dynavoid_config: parameter loading (YAML, no DDS) — usable by every core library.
add_library(dynavoid_config src/config.cpp)
target_include_directories(dynavoid_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_config PUBLIC yaml-cpp)
dynavoid_warnings(dynavoid_config)
