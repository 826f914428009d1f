add_executable(test_idl test_px4_idl.cpp)
target_link_libraries(test_idl PRIVATE dynavoid_msgs GTest::gtest_main)
dynavoid_warnings(test_idl)
gtest_discover_tests(test_idl)
