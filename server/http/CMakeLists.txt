add_library(quadlab_http STATIC
  access_guard.cpp
  app.cpp
  connection.cpp
  guarded_server.cpp
  http_util.cpp
  openapi.cpp
  openapi_schemas.cpp
  rest_routes.cpp
  route_table.cpp
  session_routes.cpp
  sse.cpp
  static_files.cpp
  sweep_routes.cpp
  sweep_streams.cpp
  version.cpp
  waiting_room.cpp)
target_include_directories(quadlab_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(quadlab_http PRIVATE QUADLAB_VERSION="${PROJECT_VERSION}")
# httplib_include.hpp is the one way to include httplib.h (it owns the Eigen-first order).
target_link_libraries(quadlab_http PUBLIC quadlab_codec PkgConfig::HTTPLIB Threads::Threads)
