#pragma once
// Numbers and Eigen values as text, written once: shortest round-trip form, so a client gets back
// exactly the doubles the solver produced. JSON cannot carry NaN or ±inf: they become null there
// (as nlohmann writes them), while CSV keeps to_chars' "inf" and "nan".
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace quadlab::server {

inline void append_number(std::string& out, double x) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, ec == std::errc() ? end : buf);
}

inline void append_json_number(std::string& out, double x) {
  if (std::isfinite(x))
    append_number(out, x);
  else
    out += "null";
}

// [v0,v1,...] in JSON.
template <class V>
void append_json_vector(std::string& out, const V& v) {
  out += '[';
  for (int i = 0; i < v.size(); ++i) {
    if (i > 0) out += ',';
    append_json_number(out, v[i]);
  }
  out += ']';
}

// ,v0,v1,... for a CSV row.
template <class V>
void append_csv_cells(std::string& out, const V& v) {
  for (int i = 0; i < v.size(); ++i) {
    out += ',';
    append_number(out, v[i]);
  }
}

template <class V>
nlohmann::json json_row(const V& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

template <class M>
nlohmann::json json_matrix(const M& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) rows.push_back(json_row(m.row(i)));
  return rows;
}

template <class V>
nlohmann::json json_rows(const std::vector<V>& vs) {
  nlohmann::json rows = nlohmann::json::array();
  for (const V& v : vs) rows.push_back(json_row(v));
  return rows;
}

}  // namespace quadlab::server
