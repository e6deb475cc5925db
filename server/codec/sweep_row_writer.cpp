#include "sweep_row_writer.hpp"

#include "sweep_codec.hpp"

namespace quadlab::server {

std::string SweepRowWriter::begin() const {
  switch (format_) {
    case RowsFormat::json_lines: return {};
    case RowsFormat::json_array: return "[";
    case RowsFormat::csv: return rows_csv_header();
  }
  return {};
}

void SweepRowWriter::append(std::string& out, const SweepRow& row) {
  switch (format_) {
    case RowsFormat::json_lines: (out += row_to_json_line(row)) += '\n'; break;
    case RowsFormat::json_array: (out += first_ ? "" : ",") += row_to_json_line(row); break;
    case RowsFormat::csv: out += row_to_csv(row); break;
  }
  first_ = false;
}

std::string SweepRowWriter::end() const { return format_ == RowsFormat::json_array ? "]" : ""; }

}  // namespace quadlab::server
