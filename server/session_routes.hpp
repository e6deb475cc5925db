#pragma once
// HTTP routes of the live sessions: /api/sessions, /api/sessions/{id}, .../commands, .../events.
#include <httplib.h>

#include "session_manager.hpp"

namespace quadlab::server {

void register_session_routes(httplib::Server& server, SessionManager& sessions);

}  // namespace quadlab::server
