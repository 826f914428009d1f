add_executable(test_planner
  test_params.cpp
  test_pyramid.cpp
  test_kinematics.cpp
  test_velocity.cpp
  test_primitive.cpp
  test_planner.cpp
  test_closed_loop.cpp
  test_session.cpp)
target_link_libraries(test_planner PRIVATE dynavoid_planner_core GTest::gtest_main)
dynavoid_warnings(test_planner)
gtest_discover_tests(test_planner)
target_compile_definitions(test_planner PRIVATE DYNAVOID_PLANNER_YAML="${PROJECT_SOURCE_DIR}/config/planner.yaml")

# The paper's planner test in one process (sim + bridge + planner cores, no DDS).
if(TARGET dynavoid_sim_core AND TARGET dynavoid_bridge_core AND TARGET dynavoid_evaluator_core)
  # The escape check of --trace (could the vehicle still have got out of the way?).
  add_library(planner_escape STATIC escape.cpp)
  target_include_directories(planner_escape PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(planner_escape PUBLIC dynavoid_sim_core)
  dynavoid_warnings(planner_escape)
  add_executable(test_escape test_escape.cpp)
  target_link_libraries(test_escape PRIVATE planner_escape GTest::gtest_main)
  dynavoid_warnings(test_escape)
  gtest_discover_tests(test_escape)
  add_executable(planner_sim_loop sim_loop.cpp)
  target_link_libraries(planner_sim_loop PRIVATE dynavoid_planner_core dynavoid_sim_core planner_escape
                        dynavoid_bridge_core dynavoid_evaluator_core yaml-cpp)
  target_compile_definitions(planner_sim_loop PRIVATE DYNAVOID_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  # --pipeline: the camera, egomotion and perception cores in the loop instead of the oracle.
  if(TARGET dynavoid_camera_core AND TARGET dynavoid_egomotion_core AND TARGET dynavoid_perception_core)
    target_link_libraries(planner_sim_loop PRIVATE dynavoid_camera_core dynavoid_egomotion_core
                          dynavoid_perception_core)
    target_compile_definitions(planner_sim_loop PRIVATE DYNAVOID_SIM_LOOP_PIPELINE=1)
  endif()
  dynavoid_warnings(planner_sim_loop)
endif()
if(TARGET planner_sim_loop)
  # Exit 0 = the mission completed without a collision (oracle obstacles).
  foreach(scen smoke system-demo)
    add_test(NAME PlannerSimLoop.${scen}
             COMMAND planner_sim_loop ${PROJECT_SOURCE_DIR}/config/scenarios/${scen}.yaml)
    set_tests_properties(PlannerSimLoop.${scen} PROPERTIES TIMEOUT 120)
  endforeach()
  # The same through the camera, egomotion and perception cores (--pipeline).
  if(TARGET dynavoid_perception_core)
    add_test(NAME PlannerSimLoop.smoke_pipeline
             COMMAND planner_sim_loop ${PROJECT_SOURCE_DIR}/config/scenarios/smoke.yaml --pipeline)
    set_tests_properties(PlannerSimLoop.smoke_pipeline PROPERTIES TIMEOUT 120)
  endif()
  # --trace's escape check sorts a collision it can tell by hand: a crosser from behind
  # (never in view) and one head-on too fast to dodge (no escape from first sight).
  foreach(case "from-behind;escape_never_seen=1 escape_none=0" "head-on;escape_never_seen=0 escape_none=1")
    list(GET case 0 _name)
    list(GET case 1 _want)
    add_test(NAME PlannerSimLoop.escape_${_name}
             COMMAND sh -c "out=$($<TARGET_FILE:planner_sim_loop> ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/escape-${_name}.yaml --trace 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 1 ] && echo \"$out\" | grep -q 'collisions=1 ' && echo \"$out\" | grep -q '${_want} escape_lost_before_report=0 escape_open_at_report=0'")
    set_tests_properties(PlannerSimLoop.escape_${_name} PROPERTIES TIMEOUT 120)
  endforeach()
  # A bad value exits 2 naming the key.
  add_test(NAME PlannerSimLoop.bad_config
           COMMAND sh -c "out=$($<TARGET_FILE:planner_sim_loop> ${PROJECT_SOURCE_DIR}/config/scenarios/smoke.yaml --set planner.v_max=-1 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 2 ] && echo \"$out\" | grep -q 'planner.yaml:v_max'")
endif()
# scripts/compare.py: its parsing and statistics (doctest), and a paired run of three
# smoke worlds whose table must show the flights (oracle obstacles, 0 collisions each).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Compare.doctest
           COMMAND ${Python3_EXECUTABLE} -m doctest ${PROJECT_SOURCE_DIR}/scripts/compare.py)
  if(TARGET planner_sim_loop)
    add_test(NAME Compare.flights_smoke
             COMMAND sh -c "out=$(${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/compare.py flights --build $<TARGET_FILE_DIR:planner_sim_loop>/.. --scenario config/scenarios/smoke.yaml --oracle --seeds 1-3 --jobs 1 --set planner.v_max=1.5 2>&1); rc=$?; echo \"$out\"; [ $rc -eq 0 ] && echo \"$out\" | grep -q '^3 worlds of smoke.yaml' && echo \"$out\" | grep -q '^| collisions a world | 0.000 | 0.000 | +0.000 ± 0.000 |' && echo \"$out\" | grep -q '^| completed | 3 of 3 | 3 of 3 |' && echo \"$out\" | grep -Eq '^\\| v_mean \\(m/s\\) \\| [0-9.]+ \\| [0-9.]+ \\| -[0-9.]+ ± '")
    set_tests_properties(Compare.flights_smoke PROPERTIES TIMEOUT 120)
    # --baseline: the baseline read from a kept base.txt gives the same table as flown,
    # and it is the file's (collisions edited to 4 a world show in the baseline column).
    set(_cmp "${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/compare.py flights --build $<TARGET_FILE_DIR:planner_sim_loop>/.. --scenario config/scenarios/smoke.yaml --oracle --seeds 1-2 --jobs 1 --set planner.v_max=1.5")
    set(_dir "${CMAKE_CURRENT_BINARY_DIR}/compare_baseline")
    add_test(NAME Compare.flights_baseline_file
             COMMAND sh -c "rm -rf ${_dir} && a=$(${_cmp} --keep ${_dir} 2>/dev/null) && b=$(${_cmp} --baseline ${_dir}/base.txt 2>/dev/null) && echo \"$b\" && [ -s ${_dir}/base.txt ] && [ \"$a\" = \"$b\" ] && sed 's/ collisions=0 / collisions=4 /' ${_dir}/base.txt > ${_dir}/edited.txt && c=$(${_cmp} --baseline ${_dir}/edited.txt 2>/dev/null) && echo \"$c\" && echo \"$c\" | grep -q '^| collisions a world | 4.000 | 0.000 | -4.000 ± 0.000 |'")
    set_tests_properties(Compare.flights_baseline_file PROPERTIES TIMEOUT 120)
    # --truth: the variant is the same code with planner_sim_loop's --truth-state (15 s of
    # one crossing-20 world through the pipeline: the true states change the flight, so
    # the two are not flown alike); with --oracle it is bad usage.
    add_test(NAME Compare.flights_truth
             COMMAND sh -c "out=$(${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/compare.py flights --build $<TARGET_FILE_DIR:planner_sim_loop>/.. --seeds 7-7 --jobs 1 --base-set scenario.duration_s=15 --truth state 2>&1); rc=$?; echo \"$out\"; bad=$(${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/compare.py flights --oracle --truth state 2>&1); brc=$?; echo \"$bad\"; [ $rc -eq 0 ] && echo \"$out\" | grep -q '^1 worlds of crossing-20.yaml, seeds 7-7, full pipeline; 0 flown alike' && echo \"$out\" | grep -Eq '^\\| v_mean \\(m/s\\) \\| [0-9.]+ \\| [0-9.]+ \\| ' && [ $brc -eq 2 ] && echo \"$bad\" | grep -q 'needs flights with the pipeline'")
    set_tests_properties(Compare.flights_truth PROPERTIES TIMEOUT 180)
  endif()
endif()
