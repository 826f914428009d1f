# bench_evaluator: CLEAR MOT per frame, Hungarian, and a whole 300 s run through the Evaluator.
add_executable(bench_evaluator ${CMAKE_CURRENT_LIST_DIR}/evaluator_bench.cpp)
target_link_libraries(bench_evaluator PRIVATE dynavoid_evaluator_core benchmark::benchmark)
dynavoid_warnings(bench_evaluator)
