add_library(quadlab_session STATIC
  flight_plan.cpp
  live_mpc.cpp
  random_id.cpp
  session.cpp
  session_events.cpp
  session_manager.cpp
  session_replan.cpp)
target_include_directories(quadlab_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadlab_session PUBLIC quadlab_runtime quadlab::core Threads::Threads)
