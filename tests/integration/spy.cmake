# dynavoid-spy list / echo / hz / latency against a real oracle run of smoke.yaml
# (sim + planner + bridge, domain 61).
if(TARGET dynavoid-spy AND TARGET dynavoid-run AND TARGET dynavoid-sim AND TARGET dynavoid-planner
   AND TARGET dynavoid-bridge)
  add_test(NAME InspectSpyOnOracleRun
           COMMAND ${DYNAVOID_INTEGRATION_DIR}/spy.sh ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  set_tests_properties(InspectSpyOnOracleRun PROPERTIES TIMEOUT 120)
endif()
