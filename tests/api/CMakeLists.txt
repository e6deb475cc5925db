# HTTP API and CLI tests: the real App in-process on a free port (server_fixture.hpp), and the
# built `quadlab` binary for the CLI. One file per endpoint group.
# Listed, not globbed: a new file is a reviewed change to this list, and a stray one is not built.
add_executable(quadlab_api_tests
    test_cli.cpp
    test_compare.cpp
    test_connection_head.cpp
    test_error_statuses.cpp
    test_hardening_http.cpp
    test_hardening_json.cpp
    test_health.cpp
    test_http_errors.cpp
    test_linearize_lqr.cpp
    test_openapi.cpp
    test_runs.cpp
    test_security.cpp
    test_serve_security.cpp
    test_sessions.cpp
    test_sessions_frame_buffer.cpp
    test_sessions_metrics.cpp
    test_sessions_recording.cpp
    test_sessions_stream.cpp
    test_static.cpp
    test_sweep_cli.cpp
    test_sweep_rows.cpp
    test_sweeps.cpp
    test_tsan_httplib_statics.cpp
    test_validation.cpp
    test_work_limits.cpp)
target_link_libraries(quadlab_api_tests PRIVATE quadlab_cli GTest::gtest_main)
target_compile_definitions(quadlab_api_tests PRIVATE QUADLAB_CLI_PATH="$<TARGET_FILE:quadlab>"
                           QUADLAB_API_DOC="${PROJECT_SOURCE_DIR}/docs/API.md")
add_dependencies(quadlab_api_tests quadlab)
gtest_discover_tests(quadlab_api_tests DISCOVERY_TIMEOUT 60)
