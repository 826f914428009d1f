# Two hosts as two network namespaces joined by a veth pair (root, iproute2): the
# sim and dynavoid-run on one, planner and bridge on the other, an oracle run of
# smoke.yaml over UDP (domain 63), and the same through a Fast DDS discovery server
# with multicast off (domain 64). Exit 77 = skipped (no network namespaces here).
if(TARGET dynavoid-run AND TARGET dynavoid-sim AND TARGET dynavoid-planner AND TARGET dynavoid-bridge)
  add_test(NAME HostsTwoNetnsUdp
           COMMAND ${DYNAVOID_INTEGRATION_DIR}/netns.sh udp ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} 63)
  add_test(NAME HostsTwoNetnsDiscoveryServer
           COMMAND ${DYNAVOID_INTEGRATION_DIR}/netns.sh discovery ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} 64)
  set_tests_properties(HostsTwoNetnsUdp HostsTwoNetnsDiscoveryServer PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()
