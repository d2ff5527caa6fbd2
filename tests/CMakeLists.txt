add_executable(floe_tests
  test_main.cpp
  helpers.cpp
  test_scene.cpp
  test_transfer.cpp
  test_decomposition.cpp)
target_link_libraries(floe_tests PRIVATE floe_lib GTest::gtest)
target_compile_definitions(floe_tests PRIVATE FLOE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
