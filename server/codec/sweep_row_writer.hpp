#pragma once
// Sweep rows as text: the one writer of `quadlab sweep --out` and of GET /api/sweeps/{id}/rows.
// JSON lines are the CLI's rows files (`sweep merge` reads them back), a JSON array is the
// server's application/json, and CSV starts with its header; every row is encoded alike.
#include <string>

#include "quadlab/sweep.hpp"

namespace quadlab::server {

enum class RowsFormat { json_lines, json_array, csv };

class SweepRowWriter {
 public:
  explicit SweepRowWriter(RowsFormat format) : format_(format) {}

  // What comes before the first row: the CSV header, "[" or nothing.
  std::string begin() const;
  // Appends one row, with what separates it from the one before.
  void append(std::string& out, const SweepRow& row);
  // What comes after the last row: "]" or nothing.
  std::string end() const;

 private:
  RowsFormat format_;
  bool first_ = true;
};

}  // namespace quadlab::server
