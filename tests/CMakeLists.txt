# Unit tests live in tests/<component>/, multi-process tests in tests/integration/,
# Google Benchmarks in tests/bench/ (built, never run by ctest).
file(GLOB DYNAVOID_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d IN LISTS DYNAVOID_TEST_DIRS)
  get_filename_component(n ${d} NAME)
  if(n STREQUAL "bench" AND NOT DYNAVOID_BUILD_BENCH)
    continue()
  endif()
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt AND NOT n IN_LIST DYNAVOID_SKIP_TESTS)
    add_subdirectory(${d})
  endif()
endforeach()
