cmake_minimum_required(VERSION 3.25)
project(dynavoid VERSION 0.1.0 LANGUAGES CXX
  DESCRIPTION "Real-time identification and avoidance of static and dynamic obstacles for quadrotors")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
# Debug information compressed (zlib) in objects and binaries: the build tree 2.1 -> 0.86 GB,
# the same for gdb. A CI machine whose disk was nearly full failed the package test (cpack
# copies every binary before stripping it) on "No space left on device".
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options($<$<CONFIG:Debug,RelWithDebInfo>:-gz>)
  add_link_options($<$<CONFIG:Debug,RelWithDebInfo>:-gz>)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(DYNAVOID_BUILD_TESTS "Build the unit and multi-process tests" ON)
option(DYNAVOID_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
set(DYNAVOID_SKIP_APPS "" CACHE STRING "apps/ folders not to build (development)")
set(DYNAVOID_SKIP_TESTS "" CACHE STRING "tests/ folders not to build (development)")

# Warnings apply to our code only (generated DDS code is built without them).
set(DYNAVOID_WARNINGS -Wall -Wextra)

include(GNUInstallDirs)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_program(FASTDDSGEN fastddsgen REQUIRED)

if(DYNAVOID_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(DYNAVOID_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Helper: a component core library or node library with our warnings.
function(dynavoid_warnings target)
  target_compile_options(${target} PRIVATE ${DYNAVOID_WARNINGS})
endfunction()

add_subdirectory(idl)

# Every component and app registers itself; the order below is the dependency order.
set(DYNAVOID_COMPONENTS common runtime sim bridge planner camera egomotion perception evaluator spy
  CACHE STRING "Components to build (a subset is handy while developing one)")
foreach(c IN LISTS DYNAVOID_COMPONENTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/components/${c}/CMakeLists.txt)
    add_subdirectory(components/${c})
  endif()
endforeach()

file(GLOB DYNAVOID_APP_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/apps/*)
foreach(d IN LISTS DYNAVOID_APP_DIRS)
  get_filename_component(app ${d} NAME)
  if(EXISTS ${d}/CMakeLists.txt AND NOT app IN_LIST DYNAVOID_SKIP_APPS)
    add_subdirectory(${d})
  endif()
endforeach()

if(DYNAVOID_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# --- install and package ------------------------------------------------------
# Binaries (each app installs itself), configs, DDS profiles, units, the report
# plotter. `cmake --install build --prefix /usr` lays out a system install;
# `cpack --config build/CPackConfig.cmake` builds dynavoid_<version>_amd64.deb.
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dynavoid/config
        PATTERN "dds" EXCLUDE)
install(FILES config/dds/profiles.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/dynavoid/dds)
install(FILES scripts/plot_report.py DESTINATION ${CMAKE_INSTALL_DATADIR}/dynavoid
        PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
file(GLOB DYNAVOID_UNITS scripts/systemd/*.service scripts/systemd/*.target)
install(FILES ${DYNAVOID_UNITS} DESTINATION lib/systemd/system)
install(FILES scripts/systemd/dynavoid.env DESTINATION ${CMAKE_INSTALL_DATADIR}/dynavoid/systemd)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME dynavoid)
set(CPACK_PACKAGE_CONTACT "dynavoid engineers")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fastdds-tools, python3-matplotlib")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# cpack and `make install` package what was built and never build themselves (CPack's
# preinstall step would otherwise rebuild the tree, also under ctest's deb test).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
set(CPACK_STRIP_FILES ON)  # RelWithDebInfo binaries are ~50 MB each; the debug info stays in the build tree
include(CPack)
