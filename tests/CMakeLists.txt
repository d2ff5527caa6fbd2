add_executable(floe_tests
  test_main.cpp)
target_link_libraries(floe_tests PRIVATE floe_lib GTest::gtest)
