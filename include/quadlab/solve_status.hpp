#pragma once
// How a solve ended, for every controller (LQR's DARE, TV-LQR's sweep, iLQR).
#include "quadlab/enum_names.hpp"

namespace quadlab {

enum class SolveStatus { converged, max_iterations, line_search_failed, diverged, cancelled };

template <>
struct EnumNames<SolveStatus> {
  static constexpr std::array<std::string_view, 5> names{"converged", "max_iterations", "line_search_failed",
                                                         "diverged", "cancelled"};
};

inline const char* to_string(SolveStatus s) { return name_of(s).data(); }

}  // namespace quadlab
