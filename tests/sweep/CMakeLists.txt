# The sweep layer's thread pool and rows file, without JSON or HTTP.
add_executable(quadlab_sweep_tests test_sweep_pool.cpp test_sweep_rows_file.cpp)
target_link_libraries(quadlab_sweep_tests PRIVATE quadlab_sweep GTest::gtest_main)
gtest_discover_tests(quadlab_sweep_tests DISCOVERY_TIMEOUT 60)
