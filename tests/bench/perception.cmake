# bench_perception: DBSCAN on 5k points and the whole per-frame perception core on
# a synthetic hover scene. Run with --benchmark_repetitions=5
# --benchmark_report_aggregates_only=true (see components/perception/README.md).
add_executable(bench_perception ${CMAKE_CURRENT_LIST_DIR}/perception_bench.cpp)
target_link_libraries(bench_perception PRIVATE dynavoid_perception_core benchmark::benchmark)
dynavoid_warnings(bench_perception)
