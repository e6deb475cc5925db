add_library(quadlab_cli STATIC
  cli.cpp
  compare_cli.cpp
  parse_error.cpp
  serve.cpp
  sweep_cli.cpp)
target_include_directories(quadlab_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadlab_cli PUBLIC quadlab_http quadlab_sweep CLI11::CLI11)
