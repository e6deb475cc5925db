// The connection layer against clients that misbehave: a body the server did not read is never
// run as a request, slow and silent clients hold no worker, heads and streams are capped, and
// what is ambiguous is refused. Each test failed before GuardedServer (issue 7, items 2–4).
#include <memory>
#include <vector>

#include "raw_socket.hpp"
#include "sse.hpp"
#include "server_fixture.hpp"
#include "session_helpers.hpp"

namespace quadlab::test {
namespace {

using namespace std::chrono_literals;

std::string with_body(const std::string& head, const std::string& body) {
  return head + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

std::string chunked(const std::string& body) {
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", body.size());
  return size + body + "\r\n0\r\n\r\n";
}

class HardeningTest : public ::testing::Test {
 protected:
  static server::AppConfig config() {
    auto c = TestServer::default_config();
    c.threads = 20;  // 4 event streams at most (rest_workers = 16), so caps are reached quickly
    c.sessions.max_sessions = 4;
    c.connections.request_timeout = 400ms;
    c.connections.linger = 200ms;
    c.connections.keep_alive_timeout = 30s;  // a close seen in these tests is never the idle one
    return c;
  }
  TestServer server_{config()};
  httplib::Client cli_ = server_.client();
};

// A request smuggled in the body of a refused one: the refusal closes the connection, so the
// smuggled DELETE is never run (before: run 6 times in 6).
TEST_F(HardeningTest, RefusedBodyIsNeverReadAsARequest) {
  const json view = create_session(cli_);
  ASSERT_TRUE(view.is_object());
  const std::string id = view["id"];
  const std::string smuggled = "DELETE /api/sessions/" + id + " HTTP/1.1\r\n" + test_host() + "Content-Length: 0\r\n\r\n";
  const std::vector<std::string> refused = {
      with_body("POST /api/nope HTTP/1.1\r\n" + test_host() + "Content-Type: application/json\r\n", smuggled),   // 404
      with_body("PUT /api/sessions/" + id + " HTTP/1.1\r\n" + test_host(), smuggled),                       // 405
      "PATCH /api/sessions/" + id + " HTTP/1.1\r\n" + test_host() + "Transfer-Encoding: chunked\r\n\r\n" + chunked(smuggled),  // 411
      "PATCH /api/sessions/" + id + " HTTP/1.1\r\n" + test_host() + "Transfer-Encoding: Chunked\r\n\r\n" + chunked(smuggled),  // 411
      with_body("POST /not-a-file HTTP/1.1\r\n" + test_host(), smuggled),                                  // static 404
  };
  for (const std::string& request : refused) {
    RawSocket s(server_.port());
    ASSERT_TRUE(s.send(request));
    EXPECT_TRUE(s.read_until_closed(3s)) << "the connection stayed open after: " << request.substr(0, 40);
    EXPECT_EQ(s.responses(), 1) << s.received();
    EXPECT_GE(s.status(), 400) << s.received();
    EXPECT_NE(s.received().find("Connection: close"), std::string::npos) << s.received();
  }
  EXPECT_EQ(cli_.Get(session_path(id).c_str())->status, 200) << "the smuggled DELETE was run";
}

// Header values are case-insensitive: "Chunked" gets the same 411 as "chunked" (before: skipped
// the check and buffered the whole body).
TEST_F(HardeningTest, ChunkedIsRecognisedInAnyCase) {
  const json view = create_session(cli_);
  ASSERT_TRUE(view.is_object());
  for (const char* coding : {"chunked", "Chunked", "CHUNKED", " chunked "}) {
    RawSocket s(server_.port());
    s.send(std::string("POST /api/sessions/") + view["id"].get<std::string>() +
           "/commands HTTP/1.1\r\n" + test_host() + "Content-Type: application/json\r\nTransfer-Encoding: " + coding +
           "\r\n\r\n" + chunked(R"({"action":"pause"})"));
    s.read_until_closed(3s);
    EXPECT_EQ(s.status(), 411) << coding << ": " << s.received();
  }
}

// Framing two readers could read two ways is refused with 400 and a close.
TEST_F(HardeningTest, AmbiguousFramingIs400) {
  const std::string body = R"({"horizon": 3})";
  const std::string head = "POST /api/runs HTTP/1.1\r\n" + test_host() + "Content-Type: application/json\r\n";
  const std::vector<std::string> ambiguous = {
      head + "Content-Length: 14\r\nContent-Length: 15\r\n\r\n" + body + " ",
      head + "Content-Length: abc\r\n\r\n" + body,
      head + "Content-Length: -1\r\n\r\n" + body,
      head + "Transfer-Encoding: gzip\r\n\r\n" + body,
      head + "Transfer-Encoding: gzip, chunked\r\n\r\n" + chunked(body),
      head + "Transfer-Encoding: chunked\r\nContent-Length: 14\r\n\r\n" + chunked(body),
  };
  for (const std::string& request : ambiguous) {
    RawSocket s(server_.port());
    s.send(request);
    EXPECT_TRUE(s.read_until_closed(3s));
    EXPECT_EQ(s.status(), 400) << request << "\n→ " << s.received();
    EXPECT_NE(s.received().find("\"bad_request\""), std::string::npos) << s.received();
  }
}

// After a request that could not be read the connection is closed at once: what follows on it
// cannot be trusted to start a request (before: kept open until the keep-alive timeout).
TEST_F(HardeningTest, UnreadableRequestsCloseTheConnection) {
  for (const char* request : {"NOT A REQUEST\r\n\r\n", "GET / HTTP/9.9\r\n\r\n", "\r\n\r\n"}) {
    RawSocket s(server_.port());
    s.send(request);
    EXPECT_TRUE(s.read_until_closed(3s)) << request;
    EXPECT_EQ(s.status(), 400) << s.received();
  }
}

// Two requests in one write get two answers, in order (before: the second was never answered).
TEST_F(HardeningTest, PipelinedRequestsAreAllAnswered) {
  RawSocket s(server_.port());
  s.send("GET /api/health HTTP/1.1\r\n" + test_host() + "\r\nGET /api/scenarios/flip HTTP/1.1\r\n" + test_host() + "\r\n"
         "GET /api/health HTTP/1.1\r\n" + test_host() + "Connection: close\r\n\r\n");
  EXPECT_TRUE(s.read_until_closed(3s));
  EXPECT_EQ(s.responses(), 3) << s.received();
  EXPECT_NE(s.received().find("\"scenario\":\"flip\""), std::string::npos);
}

// A head over the limits is 431; a head that stops coming is 408 at the request deadline.
TEST_F(HardeningTest, HeadsAreBoundedInSizeCountAndTime) {
  std::string many = "GET /api/health HTTP/1.1\r\n" + test_host();
  for (int i = 0; i < 150; ++i) many += "X-H" + std::to_string(i) + ": 1\r\n";
  std::string large = "GET /api/health HTTP/1.1\r\n" + test_host() + "X-Big: " + std::string(40 * 1024, 'a');
  for (const auto& [request, status] : {std::pair{many + "\r\n", 431}, std::pair{large, 431},
                                        std::pair{std::string("GET /api/health HTTP/1.1\r\n" + test_host()), 408}}) {
    RawSocket s(server_.port());
    s.send(request);
    EXPECT_TRUE(s.read_until_closed(5s)) << "no close for a head of " << request.size() << " bytes";
    EXPECT_EQ(s.status(), status) << s.received();
  }
}

// Clients that send a head and part of a body and then nothing, more of them than there are
// workers, do not keep a REST call from being answered (before: each held a worker until its read
// timeout). The quick client gives up long before any deadline of the server's would free a worker.
TEST(HardeningWorkers, SilentClientsHoldNoWorker) {
  auto config = TestServer::default_config();
  config.threads = 20;
  config.sessions.max_sessions = 4;
  config.connections.request_timeout = 30s;
  TestServer server(config);
  std::vector<std::unique_ptr<RawSocket>> silent;
  for (const std::string& head : std::vector<std::string>{"POST /api/runs HTTP/1.1\r\n" + test_host() + "content-length: 100\r\n\r\n{\"hori",
                                                          "POST /api/runs HTTP/1.1\r\n" + test_host() + "Content-Length: 100\r\n\r\n",
                                                          "GET /api/health HTTP/1.1\r\n" + test_host()}) {
    for (int i = 0; i < 2 * server.app().http().threads(); ++i) {
      silent.push_back(std::make_unique<RawSocket>(server.port()));
      silent.back()->send(head);
    }
  }
  httplib::Client quick = server.client();
  quick.set_read_timeout(1);
  for (int i = 0; i < 5; ++i) {
    const auto res = quick.Get("/api/health");
    ASSERT_TRUE(res) << httplib::to_string(res.error());
    EXPECT_EQ(res->status, 200);
  }
}

// Open event streams are capped per session and in all, below the worker count.
TEST_F(HardeningTest, EventStreamsAreCapped) {
  const json a = create_session(cli_);
  const json b = create_session(cli_);
  ASSERT_TRUE(a.is_object() && b.is_object());
  const auto open_stream = [&](const json& view) {
    auto s = std::make_unique<RawSocket>(server_.port());
    s->send("GET " + session_path(view["id"]) + "/events HTTP/1.1\r\n" + test_host() + "\r\n");
    s->read_until("\r\n\r\n", 3s);
    return s;
  };
  const int total = server_.app().http().threads() - server::AppConfig{}.rest_workers;  // 4
  std::vector<std::unique_ptr<RawSocket>> streams;
  for (int i = 0; i < total; ++i) {
    streams.push_back(open_stream(i % 2 == 0 ? a : b));
    EXPECT_EQ(streams.back()->status(), 200) << streams.back()->received();
  }
  const auto refused = open_stream(a);
  refused->read_until("}}", 3s);
  EXPECT_EQ(refused->status(), 503) << refused->received();
  EXPECT_NE(refused->received().find("stream_limit"), std::string::npos);
  EXPECT_NE(refused->received().find("Retry-After: 5"), std::string::npos);
  EXPECT_EQ(cli_.Get("/api/health")->status, 200);
  streams.clear();  // the places come back once the server sees the streams go
  EXPECT_TRUE(eventually([&] { return server_.app().streams().open() == 0; }));
  EXPECT_EQ(open_stream(a)->status(), 200);
}

TEST(HardeningStreams, PerSessionCap) {
  auto config = TestServer::default_config();
  config.streams_per_session = 2;
  TestServer server(config);
  httplib::Client cli = server.client();
  const json view = create_session(cli);
  ASSERT_TRUE(view.is_object());
  std::vector<std::unique_ptr<RawSocket>> streams;
  for (int i = 0; i < 3; ++i) {
    streams.push_back(std::make_unique<RawSocket>(server.port()));
    streams.back()->send("GET " + session_path(view["id"]) + "/events HTTP/1.1\r\n" + test_host() + "\r\n");
    streams.back()->read_until("\r\n\r\n", 3s);
  }
  EXPECT_EQ(streams[0]->status(), 200);
  EXPECT_EQ(streams[1]->status(), 200);
  EXPECT_EQ(streams[2]->status(), 503) << streams[2]->received();
}

// Past the connection cap a new connection is answered 503 and closed at once.
// The cap in all, as docs/API.md "Limits" gives it: the App runs max(threads, max sessions + 16)
// workers and keeps 16 from streams, so it is max(threads − 16, max sessions) (issue 29: with
// --threads 10, 32 streams, not none).
TEST(HardeningStreams, TotalCapIsThreadsLess16ButAtLeastTheSessionLimit) {
  const struct {
    int threads, sessions, cap;
  } cases[] = {{64, 32, 48}, {10, 32, 32}, {20, 4, 4}, {100, 10, 84}};
  for (const auto& c : cases) {
    auto config = TestServer::default_config();
    config.threads = c.threads;
    config.sessions.max_sessions = static_cast<std::size_t>(c.sessions);
    server::App app(config);
    EXPECT_EQ(app.streams().max_total(), c.cap) << c.threads << " threads, " << c.sessions << " sessions";
  }
}

TEST(HardeningConnections, OpenConnectionsAreCapped) {
  auto config = TestServer::default_config();
  config.connections.max_connections = 8;
  TestServer server(config);
  std::vector<std::unique_ptr<RawSocket>> idle;
  for (int i = 0; i < 8; ++i) idle.push_back(std::make_unique<RawSocket>(server.port()));
  ASSERT_TRUE(eventually([&] { return server.app().http().open_connections() == 8; }));
  RawSocket over(server.port());
  EXPECT_TRUE(over.read_until_closed(3s));
  EXPECT_EQ(over.status(), 503) << over.received();
  EXPECT_NE(over.received().find("connection_limit"), std::string::npos);
  idle.clear();
  ASSERT_TRUE(eventually([&] { return server.app().http().open_connections() == 0; }));
  httplib::Client cli = server.client();
  EXPECT_EQ(cli.Get("/api/health")->status, 200);
}

}  // namespace
}  // namespace quadlab::test
