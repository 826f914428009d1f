# One benchmark executable per *_bench.cpp; each links the libraries it names in
# DYNAVOID_BENCH_LIBS_<name> (set by a bench/<name>.cmake file next to it).
file(GLOB DYNAVOID_BENCH_CMAKE ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f IN LISTS DYNAVOID_BENCH_CMAKE)
  include(${f})
endforeach()
