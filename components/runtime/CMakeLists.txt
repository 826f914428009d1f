# dynavoid_config: parameter loading (YAML, no DDS) — usable by every core library.
add_library(dynavoid_config src/config.cpp src/diagnostics.cpp src/clock.cpp src/log.cpp
                            src/options.cpp
                            src/process.cpp)
target_include_directories(dynavoid_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_config PUBLIC yaml-cpp spdlog::spdlog CLI11::CLI11)
dynavoid_warnings(dynavoid_config)

# dynavoid_runtime: the DDS side every node shares (participant, writers/readers,
# loop, node context with diagnostics, signals, sd_notify).
add_library(dynavoid_runtime src/dds.cpp src/node.cpp)
target_include_directories(dynavoid_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_runtime PUBLIC dynavoid_config dynavoid_msgs fastrtps fastcdr
                                              PRIVATE PkgConfig::SYSTEMD)
target_compile_definitions(dynavoid_runtime
  PRIVATE DYNAVOID_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
dynavoid_warnings(dynavoid_runtime)
