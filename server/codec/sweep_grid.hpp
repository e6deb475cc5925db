#pragma once
// A sweep grid's axes applied to the Spec itself (sweep_codec.hpp has the document). A path such
// as "controller.Q[0]" is resolved once against the base spec; each of its values is read into a
// copy of the base, as merge_spec reads a spec sent to POST /api/runs (merged over the base's
// value there, then validated); and a cell takes each axis's part from its value's spec. No spec
// is written to JSON and read back.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadlab/spec.hpp"

namespace quadlab::server {

// grid["path"]: how errors name an axis.
std::string grid_field(const std::string& path);

class GridPath {
 public:
  // Throws ApiError 422 on grid["path"] when `path` is not a spec path (ident ('.' ident |
  // '[' digits ']')*) or names nothing in `base`.
  GridPath(const std::string& path, const Spec& base);

  // `base` with `value` at this path, validated; ApiError names the spec field at fault
  // ("controller.Q[0]"), as merge_spec does.
  Spec apply(const Spec& base, const nlohmann::json& value) const;

  // Copies this path's part of `from` into `to`: what apply changed, and nothing else.
  void copy(const Spec& from, Spec& to) const { copy_(from, to); }

  // What resolution makes: see sweep_grid.cpp.
  using Copy = std::function<void(const Spec& from, Spec& to)>;
  using Decode = std::function<void(Spec& spec, const nlohmann::json& value, const std::string& field)>;

 private:
  std::vector<std::string> keys_;  // the path's keys while it has no index: apply merges {k0: {k1: value}}
  bool indexed_ = false;           // past an index: apply decodes the value itself (decode_)
  std::string field_;              // the path as merge_spec names fields ("controller.Q[0]")
  Copy copy_;
  Decode decode_;
};

}  // namespace quadlab::server
