#pragma once
// The API suite in token mode (issue 25): QUADLAB_TEST_TOKEN=T makes every TestServer require T,
// and every client and raw request of the tests send it, as a script would. Unset, the servers
// ask for no token (loopback's default).
#include <cstdlib>
#include <string>

namespace quadlab::test {

inline std::string test_token() {
  const char* token = std::getenv("QUADLAB_TEST_TOKEN");
  return token == nullptr ? "" : token;
}

// The Authorization header line of a raw request: empty unless in token mode.
inline std::string test_auth() {
  const std::string token = test_token();
  return token.empty() ? "" : "Authorization: Bearer " + token + "\r\n";
}

// A raw request's Host line (the placeholder name the test servers allow), with test_auth().
inline std::string test_host() { return "Host: x\r\n" + test_auth(); }

}  // namespace quadlab::test
