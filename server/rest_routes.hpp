#pragma once
// The stateless REST routes: health, scenarios, whole runs, linearization, LQR, the OpenAPI document.
#include "session_manager.hpp"
#include "solve_gate.hpp"

#include "httplib_include.hpp"

namespace quadlab::server {

void register_rest_routes(httplib::Server& server, SessionManager& sessions, SolveGate& solves);

}  // namespace quadlab::server
