// scan_head: where a request's head ends and how much body is read ahead before a worker takes
// it, against heads written out by hand.
#include <gtest/gtest.h>

#include "connection.hpp"

namespace quadlab::test {
namespace {

using server::ConnectionLimits;
using server::RequestHead;
using server::scan_head;
using State = RequestHead::State;

TEST(ScanHead, FindsTheBlankLineAndTheContentLengthInAnyCase) {
  const ConnectionLimits limits;
  for (const char* name : {"Content-Length", "content-length", "CONTENT-LENGTH", "cOnTeNt-LeNgTh"}) {
    const std::string head = std::string("POST /api/runs HTTP/1.1\r\nHost: x\r\n") + name + ":  100 \r\n\r\n";
    const RequestHead h = scan_head(head + "{\"hori", limits);
    EXPECT_EQ(h.state, State::ready) << name;
    EXPECT_EQ(h.head_bytes, head.size()) << name;
    EXPECT_EQ(h.body_bytes, 100u) << name;
  }
}

TEST(ScanHead, ReadsNoBodyAheadWhereItIsNotOursToWaitFor) {
  const ConnectionLimits limits;
  const std::string start = "POST /api/runs HTTP/1.1\r\nContent-Length: 10\r\n";
  for (const char* extra : {"Transfer-Encoding: chunked\r\n", "Expect: 100-continue\r\n"})
    EXPECT_EQ(scan_head(start + extra + "\r\n", limits).body_bytes, 0u) << extra;
  EXPECT_EQ(scan_head("POST / HTTP/1.1\r\nContent-Length: abc\r\n\r\n", limits).body_bytes, 0u);
  EXPECT_EQ(scan_head("POST / HTTP/1.1\r\nContent-Length: 2000000\r\n\r\n", limits).body_bytes, 0u);  // a 413
  EXPECT_EQ(scan_head("GET / HTTP/1.1\r\n\r\n", limits).body_bytes, 0u);
}

TEST(ScanHead, IncompleteTooLargeAndTooMany) {
  ConnectionLimits limits;
  limits.max_head_bytes = 64;
  limits.max_headers = 2;
  EXPECT_EQ(scan_head("GET / HTTP/1.1\r\nHost: x\r\n", limits).state, State::incomplete);
  EXPECT_EQ(scan_head("GET / HTTP/1.1\r\nX: " + std::string(80, 'a'), limits).state, State::too_large);
  EXPECT_EQ(scan_head("GET / HTTP/1.1\r\nA: 1\r\nB: 2\r\n\r\n", limits).state, State::ready);
  EXPECT_EQ(scan_head("GET / HTTP/1.1\r\nA: 1\r\nB: 2\r\nC: 3\r\n\r\n", limits).state, State::too_many_headers);
  // httplib skips a line that ends in a bare "\n" and stops at the first "\r\n" line.
  const RequestHead h = scan_head("GET / HTTP/1.1\nA: 1\n\r\nrest", limits);
  EXPECT_EQ(h.state, State::ready);
  EXPECT_EQ(h.head_bytes, 22u);
}

}  // namespace
}  // namespace quadlab::test
