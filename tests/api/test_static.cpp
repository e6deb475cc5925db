// The web app's files: index, MIME types, folders, and no way out of the web root.
#include "raw_http.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

TEST_F(ServerTest, RootServesIndexHtml) {
  const auto res = cli_.Get("/");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(res->body, "<!doctype html><title>quadlab</title>");
}

TEST_F(ServerTest, FilesGetTheirMimeTypes) {
  const std::pair<const char*, const char*> files[] = {
      {"/index.html", "text/html; charset=utf-8"},
      {"/app.js", "text/javascript; charset=utf-8"},
      {"/style.css", "text/css; charset=utf-8"},
      {"/data.json", "application/json"},
      {"/sub/page.html", "text/html; charset=utf-8"},
  };
  for (const auto& [path, type] : files) {
    const auto res = cli_.Get(path);
    ASSERT_TRUE(res) << path;
    EXPECT_EQ(res->status, 200) << path;
    EXPECT_EQ(res->get_header_value("Content-Type"), type) << path;
  }
}

// At the socket: httplib's client never reads a body after a HEAD, so it could not see one.
TEST_F(ServerTest, HeadAnswersWithoutABody) {
  const RawResponse get = raw_get(server_.port(), "/app.js");
  const RawResponse head = raw_head(server_.port(), "/app.js");
  ASSERT_EQ(get.body, "console.log('quadlab');");
  EXPECT_EQ(head.status, 200);
  EXPECT_TRUE(head.closed) << "Connection: close was asked for";
  EXPECT_EQ(head.body, "") << "bytes after the head of a HEAD response";
  // The head is the GET's head: same type, and the length the GET's body would have.
  EXPECT_EQ(raw_header(head, "Content-Type"), raw_header(get, "Content-Type"));
  EXPECT_EQ(raw_header(head, "Content-Length"), std::to_string(get.body.size()));
}

TEST_F(ServerTest, MissingFilesAndFoldersWithoutIndexAre404) {
  for (const char* path : {"/nope.js", "/sub/", "/sub/nope.html", "/index.html/x"})
    expect_error(cli_.Get(path), 404, "not_found", nullptr);
}

TEST_F(ServerTest, TraversalNeverLeavesTheWebRoot) {
  const char* targets[] = {
      "/../secret.txt",           "/%2e%2e/secret.txt",         "/..%2fsecret.txt",
      "/%2e%2e%2fsecret.txt",     "/%2E%2E/secret.txt",         "/sub/../../secret.txt",
      "/sub/%2e%2e/%2e%2e/secret.txt", "/.%2e/secret.txt",      "/%252e%252e/secret.txt",
      "/..%5csecret.txt",         "/..\\secret.txt",            "/%00/../secret.txt",
      "/sub/..%2f..%2fsecret.txt", "//../secret.txt",           "/./../secret.txt",
      "/.%2e/.%2e/secret.txt",    "/%c0%ae%c0%ae/secret.txt",
  };
  for (const char* target : targets) {
    const RawResponse res = raw_get(server_.port(), target);
    EXPECT_TRUE(res.status == 404 || res.status == 400) << target << " → " << res.status;
    EXPECT_EQ(res.body.find("TOP SECRET"), std::string::npos) << target;
  }
}

TEST_F(ServerTest, DotFilesAreHidden) {
  std::ofstream(test_web_root() / ".env") << "SECRET=1";
  const RawResponse res = raw_get(server_.port(), "/.env");
  EXPECT_EQ(res.status, 404);
  EXPECT_EQ(res.body.find("SECRET"), std::string::npos);
}

TEST_F(ServerTest, SymlinksOutOfTheRootAreRefused) {
  namespace fs = std::filesystem;
  const fs::path link = test_web_root() / "escape.txt";
  std::error_code ec;
  fs::remove(link, ec);
  fs::create_symlink(test_web_root().parent_path() / "secret.txt", link);
  const RawResponse res = raw_get(server_.port(), "/escape.txt");
  EXPECT_EQ(res.status, 404);
  EXPECT_EQ(res.body.find("TOP SECRET"), std::string::npos);
}

TEST_F(ServerTest, WritingToAFileIs405WithAllow) {
  const auto res = cli_.Post("/index.html", "x", "text/plain");
  expect_error(res, 405, "method_not_allowed", nullptr);
  EXPECT_EQ(res->get_header_value("Allow"), "GET, HEAD");
  expect_error(cli_.Delete("/nope.html"), 404, "not_found", nullptr);
}

TEST(StaticFiles, AMissingWebRootGivesAHintAndTheApiStillWorks) {
  auto config = TestServer::default_config();
  config.web_root = "/nonexistent/quadlab/web";
  TestServer server(config);
  httplib::Client cli = server.client();
  const auto res = cli.Get("/");
  expect_error(res, 404, "not_found", nullptr);
  EXPECT_NE(body_json(res)["error"]["message"].get<std::string>().find("--web-root"), std::string::npos);
  const auto health = cli.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

}  // namespace
}  // namespace quadlab::test
