# bench_sim: ray-casting render time (424x240, 30 obstacles in view), physics step.
add_executable(bench_sim ${CMAKE_CURRENT_LIST_DIR}/sim_bench.cpp)
target_link_libraries(bench_sim PRIVATE dynavoid_sim_core benchmark::benchmark)
dynavoid_warnings(bench_sim)
