#include "json_parse.hpp"

#include <cmath>
#include <vector>

#include "json_fields.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

// A SAX pass that only keeps the path to the current value, to say where parsing failed. It
// stops (and keeps that path) at the first array or object deeper than `max_depth`.
class PathTracker : public json::json_sax_t {
 public:
  explicit PathTracker(std::size_t max_depth = SIZE_MAX, bool stop_at_nul = false)
      : max_depth_(max_depth), stop_at_nul_(stop_at_nul) {}

  // The path of a too-deep value, as a field: its object members down to its first array, at
  // most four of them ("model.mass" for {"model": {"mass": [[[...]]]}}).
  std::string field() const {
    std::string p;
    for (std::size_t i = 0; i + 1 < frames_.size() && i < 4 && !frames_[i].array; ++i)
      p = fields::member(p, frames_[i].key);
    return p;
  }

  // The path of the current value, or with `frames`, of one of the arrays or objects it is in.
  std::string path(std::size_t frames = SIZE_MAX) const {
    std::string p;
    for (std::size_t i = 0; i < frames_.size() && i < frames; ++i)
      p = frames_[i].array ? fields::element(p, frames_[i].index) : fields::member(p, frames_[i].key);
    return p;
  }

  // Where the first string with a NUL character is (stop_at_nul): the value's path, or for a key,
  // the path of its object (the key itself is shown in the message, escaped).
  bool nul_in_key() const { return nul_in_key_; }
  const std::string& nul_key() const { return nul_key_; }
  std::string nul_field() const { return nul_in_key_ ? path(frames_.size() - 1) : path(); }

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t& s) override { return stops_at(s) ? false : value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool key(string_t& k) override {
    if (stops_at(k)) {
      nul_in_key_ = true;
      nul_key_ = k;
      return false;
    }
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
  bool stops_at(const std::string& s) const { return stop_at_nul_ && s.find('\0') != std::string::npos; }

  std::size_t max_depth_;
  bool stop_at_nul_;
  bool nul_in_key_ = false;
  std::string nul_key_;
  std::vector<Frame> frames_;
};

struct TooDeep {};
struct NulInString {};

// Stops the DOM parse at the first value deeper than kMaxJsonDepth, before nlohmann builds it:
// 100k nested arrays would otherwise overflow the stack in the recursive copy and destructor. And
// at the first key or string with a NUL character (\u0000): no field takes one, and messages that
// quote a value (`unknown scenario "..."`) are C strings that would end there.
bool limit_depth(int depth, json::parse_event_t event, json& parsed) {
  const bool opens = event == json::parse_event_t::object_start || event == json::parse_event_t::array_start;
  if (opens && depth >= kMaxJsonDepth) throw TooDeep{};
  if ((event == json::parse_event_t::key || event == json::parse_event_t::value) && parsed.is_string() &&
      parsed.get_ref<const std::string&>().find('\0') != std::string::npos)
    throw NulInString{};
  return true;
}

std::string shown_key(const std::string& key) {
  std::string s = json(key).dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

// json::parse with the limits above, as ApiErrors: 400 bad_json, 400 too_deep, 422 for a NUL. A
// number that overflows a double escapes as json::out_of_range.
json parse_limited(const std::string& text) {
  try {
    return json::parse(text, limit_depth);
  } catch (const TooDeep&) {
    PathTracker tracker(kMaxJsonDepth);
    json::sax_parse(text, &tracker);
    throw ApiError(ErrorCode::too_deep, "nests deeper than " + std::to_string(kMaxJsonDepth) + " levels of arrays and objects",
                   tracker.field());
  } catch (const NulInString&) {
    PathTracker tracker(SIZE_MAX, true);
    json::sax_parse(text, &tracker);
    if (tracker.nul_in_key())
      throw invalid_field(tracker.nul_field(), "has a key with a NUL character (\\u0000): " + shown_key(tracker.nul_key()));
    throw invalid_field(tracker.nul_field(), "must not contain a NUL character (\\u0000)");
  } catch (const json::parse_error& e) {
    throw ApiError(ErrorCode::bad_json, e.what());
  }
}

// `text` with every number literal that overflows a double (1e999) written as 0 and padded with
// spaces to the same length, so that what else is wrong with the text, and where, stays the same.
// nlohmann's own lexer finds them, so they are exactly the tokens its parser refuses (error 406);
// it stops at the first token that is not JSON.
std::string with_finite_numbers(const std::string& text) {
  using Lexer = nlohmann::detail::lexer<json, nlohmann::detail::iterator_input_adapter<std::string::const_iterator>>;
  std::string out = text;
  Lexer lexer(nlohmann::detail::input_adapter(text));
  for (;;) {
    const auto token = lexer.scan();
    if (token == Lexer::token_type::end_of_input || token == Lexer::token_type::parse_error) break;
    if (token != Lexer::token_type::value_float || std::isfinite(lexer.get_number_float())) continue;
    // A number's token string is its literal (only digits, signs, '.', 'e'), ending where the lexer is.
    const std::size_t length = lexer.get_token_string().size();
    const std::size_t end = lexer.get_position().chars_read_total;
    if (length == 0 || end < length || end > out.size()) break;
    out.replace(end - length, length, "0" + std::string(length - 1, ' '));
  }
  return out;
}

}  // namespace

json parse_json(const std::string& text) {
  // nlohmann's lexer takes a NUL for the end of the input, so {"horizon":3}\0garbage would pass.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw ApiError(ErrorCode::bad_json, "a NUL byte at offset " + std::to_string(nul));
  try {
    return parse_limited(text);
  } catch (const json::out_of_range&) {
    // 406: a number too large for a double, which nlohmann reports before anything after it. The
    // field is at fault (422) only if the rest is JSON: a syntax error or a too-deep value further
    // on is still the 400 it would be without the number.
    try {
      parse_limited(with_finite_numbers(text));
    } catch (const json::out_of_range&) {
      // The lexer and the parser disagreed on a token: the number's 422 below is still right.
    }
    PathTracker tracker;  // parse again, only to learn where the number was
    json::sax_parse(text, &tracker);
    throw invalid_field(tracker.path(), "must be a finite number (it overflows a double)");
  }
}

}  // namespace quadlab::server
