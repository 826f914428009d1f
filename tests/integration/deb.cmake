# cpack builds dynavoid_<version>_amd64.deb from this tree's binaries; dpkg -x
# unpacks it into a scratch root and the layout and Depends are checked.
set(DYNAVOID_DEB_BINARIES)
foreach(d IN LISTS DYNAVOID_APP_DIRS)
  get_filename_component(app ${d} NAME)
  if(TARGET ${app})
    list(APPEND DYNAVOID_DEB_BINARIES ${app})
  endif()
endforeach()
add_test(NAME DeployDebPackageLayout
         COMMAND ${DYNAVOID_INTEGRATION_DIR}/deb.sh ${CMAKE_BINARY_DIR} ${PROJECT_VERSION} ${DYNAVOID_DEB_BINARIES})
set_tests_properties(DeployDebPackageLayout PROPERTIES TIMEOUT 180)
