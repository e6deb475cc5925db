#include "json_parse.hpp"

#include <vector>

#include "json_fields.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

// A SAX pass that only keeps the path to the current value, to say where parsing failed. It
// stops (and keeps that path) at the first array or object deeper than `max_depth`.
class PathTracker : public json::json_sax_t {
 public:
  explicit PathTracker(std::size_t max_depth = SIZE_MAX) : max_depth_(max_depth) {}

  // The path of a too-deep value, as a field: its object members down to its first array, at
  // most four of them ("model.mass" for {"model": {"mass": [[[...]]]}}).
  std::string field() const {
    std::string p;
    for (std::size_t i = 0; i + 1 < frames_.size() && i < 4 && !frames_[i].array; ++i)
      p = fields::member(p, frames_[i].key);
    return p;
  }

  std::string path() const {
    std::string p;
    for (const Frame& f : frames_)
      p = f.array ? fields::element(p, f.index) : fields::member(p, f.key);
    return p;
  }

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& k) override {
    frames_.back().key = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::string key;
  };

  bool open(bool array) {
    frames_.push_back({array, 0, {}});
    return frames_.size() <= max_depth_;
  }
  bool close() {
    frames_.pop_back();
    return value();
  }
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }

  std::size_t max_depth_;
  std::vector<Frame> frames_;
};

struct TooDeep {};

// Stops the DOM parse at the first value deeper than kMaxJsonDepth, before nlohmann builds it:
// 100k nested arrays would otherwise overflow the stack in the recursive copy and destructor.
bool limit_depth(int depth, json::parse_event_t event, json&) {
  const bool opens = event == json::parse_event_t::object_start || event == json::parse_event_t::array_start;
  if (opens && depth >= kMaxJsonDepth) throw TooDeep{};
  return true;
}

}  // namespace

json parse_json(const std::string& text) {
  // nlohmann's lexer takes a NUL for the end of the input, so {"horizon":3}\0garbage would pass.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw ApiError(400, ErrorCode::bad_json, "a NUL byte at offset " + std::to_string(nul));
  try {
    return json::parse(text, limit_depth);
  } catch (const TooDeep&) {
    PathTracker tracker(kMaxJsonDepth);
    json::sax_parse(text, &tracker);
    throw ApiError(400, ErrorCode::too_deep, "nests deeper than " + std::to_string(kMaxJsonDepth) + " levels of arrays and objects",
                   tracker.field());
  } catch (const json::out_of_range& e) {
    // 406: a number too large for a double. Parse again, only to learn where it was.
    PathTracker tracker;
    json::sax_parse(text, &tracker);
    throw invalid_field(tracker.path(), "must be a finite number (it overflows a double)");
  } catch (const json::parse_error& e) {
    throw ApiError(400, ErrorCode::bad_json, e.what());
  }
}

}  // namespace quadlab::server
