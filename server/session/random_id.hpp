#pragma once
// Ids nobody can guess: 128 bits from the OS's random source (getrandom), as hex. Sessions, sweeps
// and the server's token all come from here, so there is one generator to trust.
#include <cstddef>
#include <string>

namespace quadlab::server {

// `bytes` random bytes as 2·bytes lower-case hex digits. Throws std::system_error if the OS
// cannot give them (never silently weaker randomness).
std::string random_hex(std::size_t bytes);

// A type letter and 128 random bits: "s" + 32 hex digits for a session, "w" for a sweep.
// URL-safe; at 128 bits, two ids never collide in practice.
inline std::string random_id(char prefix) { return prefix + random_hex(16); }

}  // namespace quadlab::server
