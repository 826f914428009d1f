# dynavoid_evaluator_core: run metrics (CLEAR MOT, flight figures, timing
# percentiles) and the report.json / report.md / CSV writers. No DDS.
add_library(dynavoid_evaluator_core
  src/params.cpp
  src/hungarian.cpp
  src/clear_mot.cpp
  src/flight_metrics.cpp
  src/stats.cpp
  src/report.cpp
  src/evaluator.cpp)
target_include_directories(dynavoid_evaluator_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(dynavoid_evaluator_core
  PUBLIC dynavoid_common dynavoid_config Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
dynavoid_warnings(dynavoid_evaluator_core)
