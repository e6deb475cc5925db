// The rows file gives back exactly the rows appended, in order and in batches, reads no further
// than the extent it is given, and ends early (without failing) when the file is gone.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sweep_rows_file.hpp"

namespace {

using namespace quadlab;
using quadlab::server::append_rows;
using quadlab::server::RowsFileReader;

std::vector<SweepRow> some_rows(int n) {
  std::vector<SweepRow> rows;
  for (int i = 0; i < n; ++i) {
    SweepRow r;
    r.cell = i / 3;
    r.seed = 0xffffffff00000000ull + static_cast<std::uint64_t>(i);
    r.cost = i % 4 == 0 ? INFINITY : 0.5 * i;
    r.saturated_steps = i;
    r.lost = i % 2 == 0;
    r.status = i % 5 == 0 ? SolveStatus::max_iterations : SolveStatus::converged;
    r.iterations = 100 - i;
    rows.push_back(r);
  }
  return rows;
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("quadlab-rows-" + std::to_string(::getpid()) + "-" + name);
}

std::vector<SweepRow> read_all(const std::filesystem::path& path, long long rows, std::size_t batch) {
  RowsFileReader reader(path, rows);
  std::vector<SweepRow> all, some;
  while (reader.next(some, batch)) all.insert(all.end(), some.begin(), some.end());
  EXPECT_TRUE(some.empty());
  return all;
}

TEST(SweepRowsFile, GivesBackTheRowsAppendedUpToTheExtent) {
  const std::filesystem::path path = temp_file("extent");
  const std::vector<SweepRow> rows = some_rows(10);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    append_rows(out, std::span(rows).first(4), path);
    append_rows(out, std::span(rows).subspan(4), path);
  }
  for (std::size_t batch : {1u, 3u, 512u}) EXPECT_EQ(read_all(path, 10, batch), rows) << batch;
  const std::vector<SweepRow> first(rows.begin(), rows.begin() + 7);
  EXPECT_EQ(read_all(path, 7, 3), first);  // rows past the extent may be half-written: never read
  std::filesystem::remove(path);
  EXPECT_TRUE(read_all(path, 10, 3).empty());  // gone: no rows, no error
}

}  // namespace
