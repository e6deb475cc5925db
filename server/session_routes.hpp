#pragma once
// HTTP routes of the live sessions: /api/sessions, /api/sessions/{id}, .../commands, .../events.
// Eigen (through the session headers) before httplib.h: httplib pulls in <resolv.h>, whose `_res`
// macro breaks Eigen's product kernels if it is defined first.
#include "session_manager.hpp"

#include <httplib.h>

namespace quadlab::server {

void register_session_routes(httplib::Server& server, SessionManager& sessions);

}  // namespace quadlab::server
