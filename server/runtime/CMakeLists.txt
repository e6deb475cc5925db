# Header-only: the concurrency pieces the session, sweep and HTTP layers share.
add_library(quadlab_runtime INTERFACE)
target_include_directories(quadlab_runtime INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadlab_runtime INTERFACE quadlab::core Threads::Threads)
