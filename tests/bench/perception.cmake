# bench_perception: DBSCAN on 5k points and the whole per-frame perception core on
# a synthetic hover scene. Run with --benchmark_repetitions=5
# --benchmark_report_aggregates_only=true (see components/perception/README.md).
add_executable(bench_perception ${CMAKE_CURRENT_LIST_DIR}/perception_bench.cpp)
target_link_libraries(bench_perception PRIVATE dynavoid_perception_core benchmark::benchmark)
dynavoid_warnings(bench_perception)

# bench_perception_scene: a scenario replayed through the sim, camera, egomotion and
# perception cores and CLEAR MOT in one process (no DDS, sim time, faster than real
# time): accuracy figures for tuning and ablations. Not Google Benchmark: one run,
# one line of figures (components/perception/README.md "Accuracy").
if(TARGET dynavoid_sim_core AND TARGET dynavoid_camera_core AND TARGET dynavoid_egomotion_core
   AND TARGET dynavoid_evaluator_core)
  add_executable(bench_perception_scene ${CMAKE_CURRENT_LIST_DIR}/perception_scene.cpp)
  target_link_libraries(bench_perception_scene PRIVATE dynavoid_perception_core
    dynavoid_sim_core dynavoid_camera_core dynavoid_egomotion_core dynavoid_evaluator_core)
  target_compile_definitions(bench_perception_scene PRIVATE DYNAVOID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  dynavoid_warnings(bench_perception_scene)
endif()
