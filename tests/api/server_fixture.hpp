#pragma once
// The real App, started in-process on a free loopback port (cpp-httplib's own test pattern:
// bind_to_any_port, listen_after_bind on a thread, wait until running, then stop and join).
//
//   TEST_F(ServerTest, Health) { auto res = cli_.Get("/api/health"); ASSERT_TRUE(res); ... }
//
// Tests that need another configuration build a TestServer of their own:
//   auto config = TestServer::default_config();
//   config.sessions.max_sessions = 2;
//   TestServer server(config);
//   httplib::Client cli = server.client();
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "app.hpp"  // first: Eigen before httplib.h (see app.hpp)

#include <httplib.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "test_token.hpp"

namespace quadlab::test {

// A throwaway web root with a few files, and a secret beside it that traversal must not reach:
//   <tmp>/quadlab-api-<pid>/web/{index.html, app.js, style.css, data.json, sub/page.html}
//   <tmp>/quadlab-api-<pid>/secret.txt
inline std::filesystem::path test_web_root() {
  namespace fs = std::filesystem;
  static const fs::path base = fs::temp_directory_path() / ("quadlab-api-" + std::to_string(::getpid()));
  static const fs::path root = [] {
    // Gone when the test process ends: every run (and CI) made one more folder in /tmp before.
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(base, ec);
    });
    const fs::path web = base / "web";
    fs::create_directories(web / "sub");
    const auto write = [](const fs::path& p, const std::string& text) { std::ofstream(p) << text; };
    write(web / "index.html", "<!doctype html><title>quadlab</title>");
    write(web / "app.js", "console.log('quadlab');");
    write(web / "style.css", "body { margin: 0; }");
    write(web / "data.json", "{}");
    write(web / "sub" / "page.html", "<p>sub</p>");
    write(base / "secret.txt", "TOP SECRET");
    return web;
  }();
  return root;
}

class TestServer {
 public:
  static server::AppConfig default_config() {
    server::AppConfig config;
    config.web_root = test_web_root().string();
    config.log_requests = false;
    config.threads = 48;
    config.access.allow_hosts = {"x"};  // the raw-socket tests' placeholder Host
    config.access.token = test_token();
    return config;
  }

  explicit TestServer(server::AppConfig config = default_config())
      : app_(std::make_unique<server::App>(std::move(config))) {
    port_ = app_->bind("127.0.0.1", 0);
    if (port_ <= 0) throw std::runtime_error("TestServer: no free port");
    thread_ = std::thread([this] { app_->http().listen_after_bind(); });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!app_->http().is_running()) {
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("TestServer: not running");
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  ~TestServer() {
    app_->http().stop();
    thread_.join();
  }

  TestServer(const TestServer&) = delete;
  TestServer& operator=(const TestServer&) = delete;

  int port() const { return port_; }
  std::string base_url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  server::App& app() { return *app_; }

  // A fresh client; use one per thread.
  httplib::Client client() const {
    httplib::Client cli("127.0.0.1", port_);
    cli.set_connection_timeout(5);
    cli.set_read_timeout(30);
    if (!test_token().empty()) cli.set_bearer_token_auth(test_token().c_str());
    return cli;
  }

 private:
  std::unique_ptr<server::App> app_;
  int port_ = 0;
  std::thread thread_;
};

class ServerTest : public ::testing::Test {
 protected:
  TestServer server_;
  httplib::Client cli_ = server_.client();
};

// The parsed body of a response; fails the test (and returns null) when it is not JSON.
inline nlohmann::json body_json(const httplib::Result& res) {
  if (!res) {
    ADD_FAILURE() << "no response: " << httplib::to_string(res.error());
    return nullptr;
  }
  try {
    return nlohmann::json::parse(res->body);
  } catch (const nlohmann::json::exception& e) {
    ADD_FAILURE() << "not JSON (" << e.what() << "): " << res->body.substr(0, 200);
    return nullptr;
  }
}

// POSTs `body` as application/json.
inline httplib::Result post_json(httplib::Client& cli, const std::string& path, const nlohmann::json& body) {
  return cli.Post(path.c_str(), body.dump(), "application/json");
}

// Asserts the one error shape, with this status, code and field (nullptr for a null field).
inline void expect_error(const httplib::Result& res, int status, const std::string& code, const char* field) {
  ASSERT_TRUE(res) << httplib::to_string(res.error());
  EXPECT_EQ(res->status, status) << res->body;
  const nlohmann::json j = body_json(res);
  ASSERT_TRUE(j.contains("error")) << res->body;
  const nlohmann::json& e = j["error"];
  EXPECT_EQ(e.value("code", ""), code) << res->body;
  EXPECT_TRUE(e.contains("message") && e["message"].is_string()) << res->body;
  ASSERT_TRUE(e.contains("field")) << res->body;
  if (field == nullptr)
    EXPECT_TRUE(e["field"].is_null()) << res->body;
  else
    EXPECT_EQ(e["field"].is_string() ? e["field"].get<std::string>() : "<null>", field) << res->body;
}

}  // namespace quadlab::test
