// The web app's files: index, MIME types, folders, and no way out of the web root.
#include "raw_http.hpp"
#include "server_fixture.hpp"
#include "static_files.hpp"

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

// A GET with these extra header lines, at the socket: the bytes exactly as sent (a client library
// would decompress them).
RawResponse raw_get_with(int port, const std::string& target, const std::string& headers) {
  return raw_request(port, "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n" + test_auth() + headers + "Connection: close\r\n\r\n");
}

int header_count(const RawResponse& res, const std::string& name) {
  int n = 0;
  for (std::size_t at = res.head.find("\r\n" + name + ":"); at != std::string::npos;
       at = res.head.find("\r\n" + name + ":", at + 1))
    ++n;
  return n;
}

// The build writes app.js.br and app.js.gz beside app.js; they go out as they are on disk, named by
// Content-Encoding once, never compressed again (issue 10: 1.4 s of each load was brotli at run time).
TEST(StaticFiles, PrecompressedFilesAreSentAsTheyAreForTheCodingsTheClientAccepts) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(test_web_root()).parent_path() / "web-precompressed";
  fs::create_directories(root / "assets");
  const std::string js(5000, 'x'), br = "BROTLI-BYTES\x01\x02", gz = "\x1f\x8bGZIP-BYTES";
  std::ofstream(root / "assets" / "app-1a2b.js", std::ios::binary) << js;
  std::ofstream(root / "assets" / "app-1a2b.js.br", std::ios::binary) << br;
  std::ofstream(root / "assets" / "app-1a2b.js.gz", std::ios::binary) << gz;
  std::ofstream(root / "index.html") << "<!doctype html>";
  auto config = TestServer::default_config();
  config.web_root = root.string();
  TestServer server(config);
  const int port = server.port();

  const struct {
    const char* accept;
    const std::string* body;
    const char* coding;
  } cases[] = {
      {"Accept-Encoding: gzip, deflate, br\r\n", &br, "br"},
      {"Accept-Encoding: gzip\r\n", &gz, "gzip"},
      {"Accept-Encoding: BR;q=0.5, gzip;q=1\r\n", &br, "br"},
      {"Accept-Encoding: br;q=0, gzip\r\n", &gz, "gzip"},
      {"Accept-Encoding: br;q=0.0, gzip;q=0\r\n", &js, ""},
      {"Accept-Encoding: identity\r\n", &js, ""},
      {"", &js, ""},
  };
  for (const auto& c : cases) {
    const RawResponse res = raw_get_with(port, "/assets/app-1a2b.js", c.accept);
    EXPECT_EQ(res.status, 200) << c.accept;
    EXPECT_EQ(res.body, *c.body) << c.accept;
    EXPECT_EQ(raw_header(res, "Content-Encoding"), c.coding) << c.accept;
    EXPECT_LE(header_count(res, "Content-Encoding"), 1) << c.accept;
    EXPECT_EQ(raw_header(res, "Content-Type"), "text/javascript; charset=utf-8") << c.accept;
    EXPECT_EQ(raw_header(res, "Content-Length"), std::to_string(c.body->size())) << c.accept;
    EXPECT_EQ(raw_header(res, "Vary"), "Accept-Encoding") << c.accept;
    EXPECT_EQ(raw_header(res, "Cache-Control"), "public, max-age=31536000, immutable") << c.accept;
  }
  // index.html names the hashed files, so it is asked for again each time; with nothing
  // precompressed beside it, it is sent as it is.
  const RawResponse index = raw_get_with(port, "/", "Accept-Encoding: gzip, br\r\n");
  EXPECT_EQ(index.body, "<!doctype html>");
  EXPECT_EQ(raw_header(index, "Cache-Control"), "no-cache");
  EXPECT_EQ(raw_header(index, "Content-Encoding"), "");
  fs::remove_all(root);
}

TEST(StaticFiles, AcceptEncodingIsReadAsTheStandardSaysIncludingZeroWeights) {
  EXPECT_TRUE(server::accepts_coding("gzip, deflate, br", "br"));
  EXPECT_TRUE(server::accepts_coding(" br ;q=0.1", "br"));
  EXPECT_TRUE(server::accepts_coding("*", "gzip"));
  EXPECT_FALSE(server::accepts_coding("br;q=0", "br"));
  EXPECT_FALSE(server::accepts_coding("br; q=0.000", "br"));
  EXPECT_FALSE(server::accepts_coding("brotli, xgzip", "br"));
  EXPECT_FALSE(server::accepts_coding("brotli, xgzip", "gzip"));
  EXPECT_FALSE(server::accepts_coding("", "gzip"));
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

// --web-root is taken from the server's working folder (web/dist by default): the hint says so
// for a relative root, not for an absolute one, and says to install the packages first (issue 29).
TEST(StaticFiles, TheHintSaysARelativeWebRootIsTakenFromTheWorkingFolder) {
  for (const char* root : {"no/such/web/dist", "/nonexistent/quadlab/web"}) {
    SCOPED_TRACE(root);
    auto config = TestServer::default_config();
    config.web_root = root;
    TestServer server(config);
    httplib::Client cli = server.client();
    const std::string message = body_json(cli.Get("/"))["error"]["message"];
    EXPECT_EQ(message.find("relative to the working folder") != std::string::npos, root[0] != '/') << message;
    EXPECT_NE(message.find("npm ci && npm run build"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace quadlab::test
