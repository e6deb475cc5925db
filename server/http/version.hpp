#pragma once
// The project version (CMake's PROJECT_VERSION), for /api/health and `quadlab --version`.
namespace quadlab::server {

const char* version();

}  // namespace quadlab::server
