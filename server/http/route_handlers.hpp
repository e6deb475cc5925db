#pragma once
// The handlers the route table names, one per route: the stateless REST ones (rest_routes.cpp)
// the live-session ones (session_routes.cpp) and the sweep ones (sweep_routes.cpp). Their paths are in the route table only.
#include "route_context.hpp"

namespace quadlab::server {

// Stateless REST: health, scenarios, whole runs, comparisons, linearization, LQR, the OpenAPI document.
RouteFunction get_health, get_scenarios, get_scenario, post_runs, post_compare, post_linearize, post_lqr, get_openapi;
// Live sessions: create, view, edit, delete, commands, events, recording, metrics.
RouteFunction post_session, get_session, patch_session, delete_session, post_session_command, get_session_events,
    get_session_recording, get_session_metrics;
// Sweeps: start, view, cancel and forget, events, rows.
RouteFunction post_sweep, get_sweep, delete_sweep, get_sweep_events, get_sweep_rows;

}  // namespace quadlab::server
