#include "json_parse.hpp"

#include <vector>

#include "json_fields.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

// A SAX pass that only keeps the path to the current value, to say where parsing failed.
class PathTracker : public json::json_sax_t {
 public:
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
    return true;
  }
  bool close() {
    frames_.pop_back();
    return value();
  }
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }

  std::vector<Frame> frames_;
};

}  // namespace

json parse_json(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::out_of_range& e) {
    // 406: a number too large for a double. Parse again, only to learn where it was.
    PathTracker tracker;
    json::sax_parse(text, &tracker);
    throw invalid_field(tracker.path(), "must be a finite number (it overflows a double)");
  } catch (const json::parse_error& e) {
    throw ApiError(400, "bad_json", e.what());
  }
}

}  // namespace quadlab::server
