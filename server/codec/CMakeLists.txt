add_library(quadlab_codec STATIC
  json_fields.cpp
  json_parse.cpp
  recording_codec.cpp
  result_codec.cpp
  session_codec.cpp
  solve_bodies.cpp
  spec_codec.cpp
  spec_validate.cpp
  sweep_codec.cpp
  sweep_grid.cpp
  sweep_row_writer.cpp
  compare_codec.cpp
  sweep_view_codec.cpp)
target_include_directories(quadlab_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(quadlab_codec PUBLIC quadlab_sweep nlohmann_json::nlohmann_json)
# nlohmann/json is the slow header to parse: precompiled for this layer and the ones above.
target_precompile_headers(quadlab_codec PUBLIC <Eigen/Core> <nlohmann/json.hpp>)
