# The server: layers that are CMake targets, each depending only on the ones below it.
#   runtime  what the layers above share: the solve gate, the bounded ring (core and threads only)
#   session  live sessions: clock, commands, re-planner, event rings (core and threads only)
#   sweep    Monte-Carlo sweeps on a thread pool (core and threads only)
#   codec    JSON ↔ core and session types, validation, the error shape (nlohmann)
#   http     the httplib app: connections, routes, SSE, static files, OpenAPI
#   cli      the `quadlab` commands; main.cpp parses their options
# Headers are included by name (#include "session.hpp"): each target puts its own folder on the
# include path of the targets above it and of no target below.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
# The pkg-config file carries -DCPPHTTPLIB_OPENSSL_SUPPORT/ZLIB/BROTLI: the prebuilt library was
# compiled with them, and every user of httplib.h must see the same class layout.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)

add_subdirectory(runtime)
add_subdirectory(session)
add_subdirectory(sweep)
add_subdirectory(codec)
add_subdirectory(http)
add_subdirectory(cli)

add_executable(quadlab main.cpp)
target_link_libraries(quadlab PRIVATE quadlab_cli CLI11::CLI11)
