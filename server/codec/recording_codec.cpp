#include "recording_codec.hpp"

#include "number_format.hpp"
#include "result_codec.hpp"

namespace quadlab::server {

namespace {

// ,"key":[f(step 0),f(step 1),...]
template <class Cell>
void append_column(std::string& out, const char* key, const RunRecording& r, Cell cell) {
  out += ",\"";
  out += key;
  out += "\":[";
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    if (i > 0) out += ',';
    cell(out, r.steps[i]);
  }
  out += ']';
}

}  // namespace

std::string recording_to_json(const RunRecording& r) {
  std::string out;
  out.reserve(128 + r.steps.size() * 15 * 22);
  out += "{\"count\":";
  out += std::to_string(r.steps.size());
  out += ",\"total_steps\":";
  out += std::to_string(r.total);
  out += ",\"truncated\":";
  out += r.truncated() ? "true" : "false";
  out += ",\"max_steps\":";
  out += std::to_string(r.capacity);
  append_column(out, "n", r, [](std::string& o, const StepRecord& s) { o += std::to_string(s.n); });
  append_column(out, "t", r, [](std::string& o, const StepRecord& s) { append_json_number(o, s.t); });
  append_column(out, "z", r, [](std::string& o, const StepRecord& s) { append_json_vector(o, s.z); });
  append_column(out, "u", r, [](std::string& o, const StepRecord& s) { append_json_vector(o, s.u); });
  append_column(out, "z_des", r, [](std::string& o, const StepRecord& s) { append_json_vector(o, s.z_des); });
  out += '}';
  return out;
}

std::string recording_to_csv(const RunRecording& r) {
  std::string out(kTrajectoryCsvHeader);
  out.reserve(out.size() + r.steps.size() * 15 * 22);
  for (const StepRecord& s : r.steps) {
    append_number(out, s.t);
    append_csv_cells(out, s.z);
    append_csv_cells(out, s.u);  // every live step has its control: no empty cells, unlike a run's last row
    append_csv_cells(out, s.z_des);
    out += '\n';
  }
  return out;
}

}  // namespace quadlab::server
