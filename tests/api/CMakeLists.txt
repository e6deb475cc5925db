# HTTP API and CLI tests: the real App in-process on a free port (server_fixture.hpp), and the
# built `quadlab` binary for the CLI. One file per endpoint group.
file(GLOB QUADLAB_API_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)

add_executable(quadlab_api_tests ${QUADLAB_API_TEST_SOURCES})
target_link_libraries(quadlab_api_tests PRIVATE quadlab_cli GTest::gtest_main)
target_compile_definitions(quadlab_api_tests PRIVATE QUADLAB_CLI_PATH="$<TARGET_FILE:quadlab>"
                           QUADLAB_API_DOC="${PROJECT_SOURCE_DIR}/docs/API.md")
add_dependencies(quadlab_api_tests quadlab)
gtest_discover_tests(quadlab_api_tests DISCOVERY_TIMEOUT 60)
