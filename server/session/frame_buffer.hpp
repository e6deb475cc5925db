#pragma once
// What a session's rings (bounded_ring.hpp) hold: the frames and solver notes a stream reads.
#include <cstdint>
#include <string>

#include "bounded_ring.hpp"
#include "quadlab/ilqr.hpp"
#include "quadlab/types.hpp"

namespace quadlab::server {

// One simulated step as the `frame` event shows it: state z_n, the control u_n applied at it, and
// the reference z_des,n. `seq` counts every step the session ever ran (it keeps growing across
// reset and loop, where n starts again at 0; until then seq = n), so it is the SSE `id:` a
// reconnect resumes from.
struct StepRecord {
  std::uint64_t seq = 0;
  int n = 0;
  double t = 0.0;  // s, n·dt
  Vec6 z = Vec6::Zero();
  Vec2 u = Vec2::Zero();
  Vec6 z_des = Vec6::Zero();
};

// A non-frame event kept for streams: a `solver` iteration of a re-solve, or an `error`.
enum class NoteKind { solver, error };

struct Note {
  std::uint64_t seq = 0;
  NoteKind kind = NoteKind::solver;
  std::uint64_t revision = 0;  // the session revision it belongs to
  IterationInfo iteration;     // solver
  std::string message;         // error
};

}  // namespace quadlab::server
