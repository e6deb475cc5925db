// A path is resolved by walking it down the Spec's own types, each struct with a table of its JSON
// names (those of spec_to_json), so it is refused exactly where a lookup in the spec's JSON would
// fail, with the same messages. Resolution keeps typed accessors (Spec& → the member), from which
// a path's copy and, past an index, its decoder are made.
#include "sweep_grid.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <type_traits>

#include "json_fields.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

using nlohmann::json;
namespace f = fields;

namespace {

// One step of a path: a key ("controller") or an index ([0]).
struct PathStep {
  std::string key;  // empty for an index
  std::size_t index = 0;
};

// ident ('.' ident | '[' digits ']')*, ident = [A-Za-z_][A-Za-z0-9_]*.
std::vector<PathStep> parse_path(const std::string& path) {
  const ApiError not_a_path = invalid_field(grid_field(path), "is not a spec path (like controller.Q[0] or model.mass)");
  std::vector<PathStep> steps;
  std::size_t i = 0;
  const auto ident = [&] {
    const std::size_t start = i;
    while (i < path.size() && (std::isalnum(static_cast<unsigned char>(path[i])) || path[i] == '_')) ++i;
    if (i == start || std::isdigit(static_cast<unsigned char>(path[start]))) throw not_a_path;
    steps.push_back({path.substr(start, i - start), 0});
  };
  ident();
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      ident();
    } else if (path[i] == '[') {
      const std::size_t start = ++i;
      while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i]))) ++i;
      if (i == start || i - start > 6 || i >= path.size() || path[i] != ']') throw not_a_path;
      steps.push_back({{}, std::stoul(path.substr(start, i - start))});
      ++i;
    } else {
      throw not_a_path;
    }
  }
  return steps;
}

// A path's steps, taken one at a time; each refusal is the one a lookup in the spec's JSON makes.
class Walk {
 public:
  explicit Walk(const std::string& path) : path_(path), steps_(parse_path(path)) {}

  bool done() const { return next_ == steps_.size(); }
  bool indexed() const { return indexed_; }
  const std::string& field() const { return field_; }
  const std::vector<PathStep>& steps() const { return steps_; }

  // At an object: the next step's key, if `known(key)`.
  template <class Known>
  std::string_view key(const Known& known) {
    const PathStep& s = steps_[next_];
    if (s.key.empty()) throw past_end();
    if (!known(std::string_view(s.key))) throw not_a_field();
    field_ = f::member(field_, s.key);
    ++next_;
    return s.key;
  }
  // At an array of `size` (0 for a JSON null): the next step's index.
  std::size_t index(std::size_t size) {
    const PathStep& s = steps_[next_];
    if (!s.key.empty()) throw not_a_field();
    if (s.index >= size) throw past_end();
    field_ = f::element(field_, s.index);
    ++next_;
    indexed_ = true;
    return s.index;
  }
  // At a number, a string or the like: nothing may follow.
  void leaf() const {
    if (!done()) throw steps_[next_].key.empty() ? past_end() : not_a_field();
  }

 private:
  ApiError not_a_field() const { return invalid_field(grid_field(path_), "is not a field of the spec"); }
  ApiError past_end() const {
    return invalid_field(grid_field(path_), "indexes past the end of an array of the spec (or into a non-array)");
  }

  const std::string path_;
  const std::vector<PathStep> steps_;
  std::size_t next_ = 0;
  bool indexed_ = false;
  std::string field_;
};

// What a member's type does not say: a thrust limit is JSON null when neither rotor is limited
// (spec_codec.cpp), and a null side of it is open, at ∓∞.
enum class Shape { plain, limit_min, limit_max };

template <class T, class M>
struct Field {
  std::string_view name;
  M T::*member;
  Shape shape;
};
template <class T, class M>
constexpr Field<T, M> named(std::string_view name, M T::*member, Shape shape = Shape::plain) {
  return {name, member, shape};
}

// Each struct's members by their JSON names.
template <class T>
struct Tag {};
constexpr auto fields_of(Tag<Spec>) {
  return std::make_tuple(named("scenario", &Spec::scenario), named("model", &Spec::model),
                         named("horizon", &Spec::horizon), named("initial_state", &Spec::initial_state),
                         named("reference", &Spec::reference), named("controller", &Spec::controller),
                         named("disturbance", &Spec::disturbance), named("on_end", &Spec::on_end));
}
constexpr auto fields_of(Tag<ModelParams>) {
  using M = ModelParams;
  return std::make_tuple(named("mass", &M::mass), named("inertia", &M::inertia), named("arm", &M::arm),
                         named("gravity", &M::gravity), named("dt", &M::dt), named("integrator", &M::integrator));
}
constexpr auto fields_of(Tag<ReferenceSpec>) {
  using R = ReferenceSpec;
  return std::make_tuple(named("type", &R::type), named("target", &R::target), named("radius", &R::radius),
                         named("period_steps", &R::period_steps), named("theta", &R::theta));
}
constexpr auto fields_of(Tag<Segment>) {
  return std::make_tuple(named("from", &Segment::from), named("to", &Segment::to), named("Q", &Segment::Q),
                         named("target", &Segment::target));
}
constexpr auto fields_of(Tag<MpcSettings>) {
  using M = MpcSettings;
  return std::make_tuple(named("horizon", &M::horizon), named("replan_every", &M::replan_every),
                         named("max_iterations", &M::max_iterations), named("delay_steps", &M::delay_steps));
}
constexpr auto fields_of(Tag<ControllerSpec>) {
  using C = ControllerSpec;
  return std::make_tuple(named("type", &C::type), named("Q", &C::Q), named("R", &C::R),
                         named("schedule", &C::schedule), named("u_min", &C::u_min, Shape::limit_min),
                         named("u_max", &C::u_max, Shape::limit_max), named("max_iterations", &C::max_iterations),
                         named("tolerance", &C::tolerance), named("initial_controls", &C::initial_controls),
                         named("mpc", &C::mpc));
}
constexpr auto fields_of(Tag<DisturbanceSpec>) {
  using D = DisturbanceSpec;
  return std::make_tuple(named("enabled", &D::enabled), named("period_steps", &D::period_steps),
                         named("magnitude", &D::magnitude), named("seed", &D::seed));
}

// The member an accessor (Spec& → member&) reaches.
template <class At>
using Member = std::remove_cvref_t<decltype(std::declval<const At&>()(std::declval<Spec&>()))>;

// A value for a member reached past an index, read as merge_spec reads it there: a vector's
// number (a thrust limit's may be null), a segment, or a segment's from, to, Q or target.
template <class T>
T decode(const json& v, const std::string& at, Shape shape) {
  if constexpr (std::is_same_v<T, double>) {
    if (shape != Shape::plain && v.is_null()) return shape == Shape::limit_min ? -INFINITY : INFINITY;
    return f::number(v, at);
  } else if constexpr (std::is_same_v<T, int>) {
    return f::integer(v, at);
  } else if constexpr (std::is_same_v<T, Vec6>) {
    return f::vec6(v, at);
  } else if constexpr (std::is_same_v<T, Segment>) {
    return segment_from_json(v, at);
  } else {
    throw std::logic_error("no spec member of this type lies past an index");
  }
}

struct Resolved {
  GridPath::Copy copy;
  GridPath::Decode decode;  // past an index only
};

template <class At>
Resolved terminal(const Walk& w, At at, Shape shape) {
  Resolved r{[at](const Spec& from, Spec& to) { at(to) = at(from); }, nullptr};
  if (w.indexed())
    r.decode = [at, shape](Spec& s, const json& v, const std::string& field) {
      at(s) = decode<Member<At>>(v, field, shape);
    };
  return r;
}

// Follows the rest of the walk from the member `at` reaches in `base`.
template <class At>
Resolved resolve(Walk& w, const Spec& base, At at, Shape shape = Shape::plain) {
  using T = Member<At>;
  if (w.done()) return terminal(w, at, shape);
  if constexpr (requires { fields_of(Tag<T>{}); }) {
    const auto fields = fields_of(Tag<T>{});
    const std::string_view key = w.key([&](std::string_view k) {
      return std::apply([&](const auto&... x) { return ((x.name == k) || ...); }, fields);
    });
    Resolved r;
    const auto follow = [&](const auto& x) {
      if (x.name == key) r = resolve(w, base, [at, m = x.member](auto& s) -> auto& { return at(s).*m; }, x.shape);
    };
    std::apply([&](const auto&... x) { (follow(x), ...); }, fields);
    return r;
  } else if constexpr (std::is_same_v<T, Vec6> || std::is_same_v<T, Vec2>) {
    const T& v = at(base);
    const bool null = shape != Shape::plain && !std::isfinite(v[0]) && !std::isfinite(v[1]);
    const std::size_t i = w.index(null ? 0 : static_cast<std::size_t>(v.size()));
    return resolve(w, base, [at, i](auto& s) -> auto& { return at(s)[static_cast<Eigen::Index>(i)]; }, shape);
  } else if constexpr (std::is_same_v<T, std::vector<Segment>>) {
    const std::size_t j = w.index(at(base).size());
    return resolve(w, base, [at, j](auto& s) -> auto& { return at(s)[j]; });
  } else {
    w.leaf();  // throws: the path goes on past a number, a string or an enum
    return {};
  }
}

}  // namespace

std::string grid_field(const std::string& path) { return "grid[\"" + path + "\"]"; }

GridPath::GridPath(const std::string& path, const Spec& base) {
  Walk w(path);
  Resolved r = resolve(w, base, [](auto& s) -> auto& { return s; });
  copy_ = std::move(r.copy);
  decode_ = std::move(r.decode);
  indexed_ = w.indexed();
  field_ = w.field();
  if (!indexed_)
    for (const PathStep& s : w.steps()) keys_.push_back(s.key);
}

Spec GridPath::apply(const Spec& base, const json& value) const {
  if (!indexed_) {  // {k0: {k1: value}}, merged as any partial spec is
    json partial = value;
    for (auto k = keys_.rbegin(); k != keys_.rend(); ++k) {
      json outer = json::object();
      outer[*k] = std::move(partial);
      partial = std::move(outer);
    }
    return merge_spec(base, partial);
  }
  Spec s = base;
  decode_(s, value, field_);
  validate(s);
  return s;
}

}  // namespace quadlab::server
