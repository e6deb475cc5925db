#pragma once
// Small helpers shared by the live-session tests.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server_fixture.hpp"

namespace quadlab::test {

using nlohmann::json;
using namespace std::chrono_literals;

inline std::string session_path(const std::string& id) { return "/api/sessions/" + id; }

// POST /api/sessions; returns the 201 view (null and a test failure otherwise).
inline json create_session(httplib::Client& cli, const json& spec = json::object(), double speed = 1.0) {
  const auto res = post_json(cli, "/api/sessions", {{"spec", spec}, {"speed", speed}});
  if (!res || res->status != 201) {
    ADD_FAILURE() << "create failed: " << (res ? res->body : httplib::to_string(res.error()));
    return nullptr;
  }
  return body_json(res);
}

inline json get_view(httplib::Client& cli, const std::string& id) { return body_json(cli.Get(session_path(id).c_str())); }

inline httplib::Result patch_json(httplib::Client& cli, const std::string& id, const json& body) {
  return cli.Patch(session_path(id).c_str(), body.dump(), "application/json");
}

inline httplib::Result command(httplib::Client& cli, const std::string& id, const json& body) {
  return post_json(cli, session_path(id) + "/commands", body);
}

// Polls pred every 20 ms until it holds or the timeout passes.
inline bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return pred();
}

}  // namespace quadlab::test
