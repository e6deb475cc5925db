#include "version.hpp"

namespace quadlab::server {

// QUADLAB_VERSION comes from server/CMakeLists.txt; only this file depends on it.
const char* version() { return QUADLAB_VERSION; }

}  // namespace quadlab::server
