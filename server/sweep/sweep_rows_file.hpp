#pragma once
// A sweep's rows file: SweepRow records as they are in memory, appended in run order. Storing a
// row costs no encoding and serving it no parsing; the codec encodes rows as they are served
// (JSON or CSV). The bytes are this build's layout, read only by the process that wrote them: the
// file lives in the server's own folder and leaves with it.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <span>
#include <vector>

#include "quadlab/sweep.hpp"

namespace quadlab::server {

// The file's first `bytes` are `rows` whole records.
struct RowsExtent {
  std::uintmax_t bytes = 0;
  long long rows = 0;
};

// Appends the records; throws std::runtime_error naming `path` when the write fails.
void append_rows(std::ofstream& file, std::span<const SweepRow> rows, const std::filesystem::path& path);

// Reads a rows file's first `rows` records, a batch at a time.
class RowsFileReader {
 public:
  RowsFileReader(const std::filesystem::path& path, long long rows);

  // Replaces `out` with up to `max` next records; false (and `out` empty) at the end, or when the
  // file went away under the reader.
  bool next(std::vector<SweepRow>& out, std::size_t max);
  bool done() const { return left_ == 0; }

 private:
  std::ifstream in_;
  long long left_;
};

}  // namespace quadlab::server
