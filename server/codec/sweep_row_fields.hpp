#pragma once
// A sweep row's 12 fields, named once, in column order: the JSON writer and reader and the CSV
// header and row (sweep_codec.cpp) and the OpenAPI SweepRow schema are all made from this table.
#include <array>
#include <cstdint>
#include <string_view>
#include <variant>

#include "quadlab/sweep.hpp"

namespace quadlab::server {

// The member a field reads and writes; its type says how it is encoded. A double is a metric:
// +∞ (a run that blew up) is JSON null and CSV "inf".
using SweepRowMember = std::variant<int SweepRow::*, std::uint64_t SweepRow::*, double SweepRow::*, bool SweepRow::*,
                                    SolveStatus SweepRow::*>;

struct SweepRowField {
  std::string_view name;
  SweepRowMember member;
};

inline constexpr std::array<SweepRowField, 12> kSweepRowFields{{
    {"cell", &SweepRow::cell},
    {"seed", &SweepRow::seed},
    {"cost", &SweepRow::cost},
    {"max_position_error", &SweepRow::max_position_error},
    {"rms_position_error", &SweepRow::rms_position_error},
    {"max_abs_u", &SweepRow::max_abs_u},
    {"saturated_steps", &SweepRow::saturated_steps},
    {"final_error", &SweepRow::final_error},
    {"lost", &SweepRow::lost},
    {"success", &SweepRow::success},
    {"status", &SweepRow::status},
    {"iterations", &SweepRow::iterations},
}};

// One lambda per member type, for std::visit over a field's member pointer.
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;  // clang 14 does not deduce an aggregate's arguments (C++20's P1816)

}  // namespace quadlab::server
