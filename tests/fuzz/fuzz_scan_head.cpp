// libFuzzer: the HTTP head scanner (server/http/connection.cpp, scan_head), which decides from the bytes
// read so far whether a request's head is complete, too large, or has too many headers, and how
// much body to read ahead. The first two input bytes pick small limits, so that the limits are hit;
// the third splits the rest, so that reading more bytes is checked against reading fewer.
#include <cstdint>
#include <string>
#include <string_view>

#include "connection.hpp"
#include "fuzz_check.hpp"

using quadlab::server::ConnectionLimits;
using quadlab::server::RequestHead;
using quadlab::server::scan_head;

namespace {

std::string describe(const RequestHead& h) {
  return "state " + std::to_string(int(h.state)) + " head " + std::to_string(h.head_bytes) + " body " +
         std::to_string(h.body_bytes);
}

void check(std::string_view data, const ConnectionLimits& limits, const RequestHead& h) {
  switch (h.state) {
    case RequestHead::State::ready:
      QUADLAB_FUZZ_CHECK(h.head_bytes > 0 && h.head_bytes <= data.size(), describe(h));
      QUADLAB_FUZZ_CHECK(h.head_bytes <= limits.max_head_bytes, describe(h));
      QUADLAB_FUZZ_CHECK(h.body_bytes <= limits.max_read_ahead_body, describe(h));
      // The head ends at a blank line: "\r\n" alone, or "\n\r\n".
      QUADLAB_FUZZ_CHECK(data.substr(0, h.head_bytes).ends_with("\r\n"), describe(h));
      QUADLAB_FUZZ_CHECK(h.head_bytes == 2 || data.substr(0, h.head_bytes).ends_with("\n\r\n"), describe(h));
      break;
    case RequestHead::State::incomplete:
      QUADLAB_FUZZ_CHECK(data.size() <= limits.max_head_bytes, describe(h));
      QUADLAB_FUZZ_CHECK(data.find("\n\r\n") == std::string_view::npos && !data.starts_with("\r\n"), describe(h));
      QUADLAB_FUZZ_CHECK(h.head_bytes == 0 && h.body_bytes == 0, describe(h));
      break;
    case RequestHead::State::too_large:
    case RequestHead::State::too_many_headers:
      QUADLAB_FUZZ_CHECK(h.body_bytes == 0, describe(h));
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  if (size < 3) return 0;
  ConnectionLimits limits;
  limits.max_head_bytes = 16 + bytes[0] * 4;  // 16..1036
  limits.max_headers = bytes[1] % 16;
  limits.max_read_ahead_body = bytes[1] < 128 ? 64 : limits.max_read_ahead_body;
  const std::string_view data(reinterpret_cast<const char*>(bytes) + 3, size - 3);

  const RequestHead full = scan_head(data, limits);
  check(data, limits, full);
  // Bytes that arrive later never change what the earlier ones decided.
  const std::string_view prefix = data.substr(0, bytes[2] * data.size() / 255);
  const RequestHead part = scan_head(prefix, limits);
  check(prefix, limits, part);
  if (part.state != RequestHead::State::incomplete) {
    QUADLAB_FUZZ_CHECK(part.state == full.state && part.head_bytes == full.head_bytes && part.body_bytes == full.body_bytes,
                       describe(part) + " then " + describe(full));
  }
  // Under the default limits too.
  check(data, ConnectionLimits{}, scan_head(data, ConnectionLimits{}));
  return 0;
}
