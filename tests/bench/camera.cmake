# bench_camera: the whole camera chain on synthetic 424x240 frames, and the PCL
# reference (pcl::VoxelGrid + pcl::RadiusOutlierRemoval) on the same frames, and the
# ego-motion core on the chain's output.
# Not `segmentation`: it pulls features -> 2d -> VTK, whose Debian config fails on a
# missing MPI::MPI_C target. VoxelGrid and RadiusOutlierRemoval need only these.
find_package(PCL 1.13 REQUIRED COMPONENTS common filters kdtree search)
add_executable(bench_camera ${CMAKE_CURRENT_LIST_DIR}/camera_bench.cpp)
target_include_directories(bench_camera SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_camera PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_camera PRIVATE dynavoid_camera_core dynavoid_egomotion_core
  benchmark::benchmark ${PCL_LIBRARIES})
dynavoid_warnings(bench_camera)
