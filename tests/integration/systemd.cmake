# The systemd units pass systemd-analyze verify.
add_test(NAME DeploySystemdUnitsVerify
         COMMAND ${DYNAVOID_INTEGRATION_DIR}/verify_units.sh ${PROJECT_SOURCE_DIR} ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
