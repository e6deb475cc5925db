#pragma once
// What a route handler works with, and its signature: the route table (route_table.cpp) names
// one handler per route, and App registers them all from it.
#include "httplib_include.hpp"

namespace quadlab::server {

class SessionManager;
class SolveGate;
class StreamGate;
class SweepManager;

struct RouteContext {
  SessionManager& sessions;
  SolveGate& solves;
  StreamGate& streams;
  SweepManager& sweeps;
};

// Throws ApiError for the error shape; App wraps every handler in guarded().
using RouteFunction = void(const httplib::Request& req, httplib::Response& res, RouteContext& context);
using RouteHandler = RouteFunction*;

}  // namespace quadlab::server
