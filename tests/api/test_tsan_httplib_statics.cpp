// Under ThreadSanitizer only: ends one chunked response before any test runs.
//
// Debian's libcpp-httplib is not built with TSan. The first chunked response to end builds a
// function-local static in it (write_content_chunked's "0\r\n\r\n" end marker); later ones read it
// after the guard's fast-path acquire load, which TSan cannot see in an uninstrumented library. Two
// streams of one server ending together then look like a race on that string (seen once in the
// API suite). Built here, on a server whose threads are all joined before the first test, the
// string happens-before every later read in a way TSan does see. (A suppression cannot be this
// narrow: TSan matches `race:` patterns against every frame, and every handler runs under httplib.)
#if defined(__SANITIZE_THREAD__)

#include <gtest/gtest.h>

#include "session_helpers.hpp"
#include "sse_reader.hpp"

namespace quadlab::test {
namespace {

class HttplibStatics : public ::testing::Environment {
 public:
  void SetUp() override {
    TestServer server;
    httplib::Client cli = server.client();
    const std::string id = create_session(cli)["id"];
    SseReader stream(server, session_path(id) + "/events");
    ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return !evs.empty(); }));
    ASSERT_EQ(cli.Delete(session_path(id).c_str())->status, 204);
    ASSERT_TRUE(stream.wait_until_ended(std::chrono::seconds(10))) << "the stream did not end by its last chunk";
  }
};

[[maybe_unused]] const auto* const kHttplibStatics = ::testing::AddGlobalTestEnvironment(new HttplibStatics);

}  // namespace
}  // namespace quadlab::test

#endif
