# The session layer alone: no JSON, no HTTP. These link quadlab_session and nothing above it, so
# a session header that reached for nlohmann or httplib would not build here either.
add_executable(quadlab_session_tests test_session_flight.cpp test_session_history.cpp test_session_outcomes.cpp test_session_replan.cpp test_session_gate.cpp test_flight_plan.cpp test_random_id.cpp)
target_link_libraries(quadlab_session_tests PRIVATE quadlab_session GTest::gtest_main)
gtest_discover_tests(quadlab_session_tests DISCOVERY_TIMEOUT 60)
