# bench_planner: planner step with 5..100 obstacles and the eq. 20 solver alone.
add_executable(bench_planner ${CMAKE_CURRENT_LIST_DIR}/planner_bench.cpp)
target_link_libraries(bench_planner PRIVATE dynavoid_planner_core benchmark::benchmark)
dynavoid_warnings(bench_planner)
