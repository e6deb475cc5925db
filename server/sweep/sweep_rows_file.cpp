#include "sweep_rows_file.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace quadlab::server {

static_assert(std::is_trivially_copyable_v<SweepRow>, "rows are stored as their bytes");

void append_rows(std::ofstream& file, std::span<const SweepRow> rows, const std::filesystem::path& path) {
  file.write(reinterpret_cast<const char*>(rows.data()), static_cast<std::streamsize>(rows.size_bytes()));
  file.flush();
  if (!file) throw std::runtime_error("cannot write the rows file " + path.string());
}

RowsFileReader::RowsFileReader(const std::filesystem::path& path, long long rows)
    : in_(path, std::ios::binary), left_(rows) {}

bool RowsFileReader::next(std::vector<SweepRow>& out, std::size_t max) {
  out.resize(static_cast<std::size_t>(std::min<long long>(left_, static_cast<long long>(max))));
  if (!out.empty() && in_) {
    in_.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(out.size() * sizeof(SweepRow)));
    out.resize(static_cast<std::size_t>(in_.gcount()) / sizeof(SweepRow));  // short: the file went away
  } else {
    out.clear();
  }
  left_ = in_ ? left_ - static_cast<long long>(out.size()) : 0;
  return !out.empty();
}

}  // namespace quadlab::server
