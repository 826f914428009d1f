# Google Benchmark of the bridge core (never run by ctest).
add_executable(bench_bridge ${CMAKE_CURRENT_LIST_DIR}/bridge_bench.cpp)
target_link_libraries(bench_bridge PRIVATE dynavoid_bridge_core benchmark::benchmark)
dynavoid_warnings(bench_bridge)
