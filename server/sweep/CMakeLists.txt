add_library(quadlab_sweep STATIC
  sweep_job.cpp
  sweep_manager.cpp
  sweep_pool.cpp
  sweep_rows_file.cpp)
target_include_directories(quadlab_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadlab_sweep PUBLIC quadlab_session quadlab_runtime Threads::Threads)
