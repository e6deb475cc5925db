# The server layer: JSON codecs, validation, CLI, HTTP routes, live sessions.
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
# The pkg-config file carries -DCPPHTTPLIB_OPENSSL_SUPPORT/ZLIB/BROTLI: the prebuilt library was
# compiled with them, and every user of httplib.h must see the same class layout.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)

# Everything but main.cpp, so files added beside these (sessions, SSE) join the library unasked.
file(GLOB QUADLAB_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM QUADLAB_SERVER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

add_library(quadlab_server STATIC ${QUADLAB_SERVER_SOURCES})
target_include_directories(quadlab_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(quadlab_server PRIVATE QUADLAB_VERSION="${PROJECT_VERSION}")
target_link_libraries(quadlab_server PUBLIC
  quadlab::core nlohmann_json::nlohmann_json PkgConfig::HTTPLIB Threads::Threads)
# Precompiled, and so first in every server and API-test source: nlohmann/json is the slow header
# to parse, and Eigen must come before httplib.h, whose <resolv.h> defines a `_res` macro that
# breaks Eigen's product kernels (a matter of include order otherwise easy to get wrong).
target_precompile_headers(quadlab_server PUBLIC <Eigen/Core> <nlohmann/json.hpp>)

add_executable(quadlab main.cpp)
target_link_libraries(quadlab PRIVATE quadlab_server CLI11::CLI11)
