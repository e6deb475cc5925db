// quadlab sweep FILE [--jobs N] [--shard i/n] [--out rows.jsonl|rows.csv] and quadlab sweep merge FILES...
// Rows go to --out in run order as they finish, the aggregates (the same JSON from a whole run and
// from merging its shards' rows) to stdout, progress to stderr.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "api_error.hpp"
#include "cli.hpp"
#include "cli_io.hpp"
#include "json_parse.hpp"
#include "sweep_codec.hpp"
#include "sweep_pool.hpp"
#include "sweep_row_writer.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

RunRange parse_shard(const std::string& text, long long runs) {
  if (text.empty()) return {0, runs};
  int i = -1, n = 0;
  char slash = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> i >> slash >> n) || slash != '/' || (in >> extra) || n < 1 || n > 100000 || i < 0 || i >= n)
    throw invalid_field("--shard", "must be i/n with 0 ≤ i < n ≤ 100000, like 0/4");
  return shard_range(runs, i, n);
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, s < 10 ? "%.1f s" : "%.0f s", s);
  return buf;
}

// A bar redrawn in place on a terminal; otherwise a plain line about once a second.
class ProgressPrinter {
 public:
  ProgressPrinter(std::ostream& err, bool terminal) : err_(err), terminal_(terminal) {}

  void operator()(const SweepProgress& p) {
    const double fraction = p.total > 0 ? static_cast<double>(p.done) / static_cast<double>(p.total) : 1.0;
    const int percent = static_cast<int>(fraction * 100);
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(fraction * kWidth);
      err_ << "\r[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << percent << "%  "
           << p.done << "/" << p.total << " runs  ETA " << seconds(p.eta_s) << "   " << std::flush;
    } else if (p.done == p.total || p.elapsed_s >= last_line_s_ + 1.0) {
      last_line_s_ = p.elapsed_s;
      if (p.done == p.total && printed_end_) return;
      printed_end_ = p.done == p.total;
      err_ << "sweep: " << p.done << "/" << p.total << " runs (" << percent << "%), " << seconds(p.elapsed_s)
           << " elapsed, ETA " << seconds(p.eta_s) << '\n' << std::flush;
    }
  }

  void finish() {
    if (terminal_) err_ << '\n';
  }

 private:
  std::ostream& err_;
  bool terminal_;
  double last_line_s_ = 0.0;
  bool printed_end_ = false;
};

int run_sweep_file(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  const SweepRequest request = parse_sweep(read_json_file(o.args[0], "FILE"));
  const Sweep& sweep = request.sweep;
  const RunRange range = parse_shard(o.shard, sweep.runs());
  if (o.jobs < 0 || o.jobs > 1024) throw invalid_field("--jobs", "must be from 0 (the cores) to 1024");

  std::ofstream rows_file;
  const bool csv = o.out.size() >= 4 && o.out.compare(o.out.size() - 4, 4, ".csv") == 0;
  SweepRowWriter writer(csv ? RowsFormat::csv : RowsFormat::json_lines);
  if (!o.out.empty()) {
    rows_file.open(o.out, std::ios::binary | std::ios::trunc);
    if (!rows_file) throw ApiError(ErrorCode::bad_input, "cannot write " + o.out, "--out");
    rows_file << writer.begin();
  }
  SweepAggregator aggregator(static_cast<int>(sweep.seeds.size()));
  ProgressPrinter progress(err, o.progress_terminal);
  SweepPoolOptions pool;
  pool.jobs = o.jobs;
  std::string line;
  run_sweep_pool(sweep, range, pool, [&](long long, const SweepRow& row) {
    aggregator.add(row);
    if (!rows_file.is_open()) return;
    line.clear();
    writer.append(line, row);
    rows_file << line;
  }, [&](const SweepProgress& p) { progress(p); });
  progress.finish();
  if (rows_file.is_open()) {
    rows_file << writer.end();
    rows_file.close();
    if (!rows_file) throw ApiError(ErrorCode::bad_input, "cannot write " + o.out, "--out");
  }
  out << aggregates_to_json(aggregator.finish()).dump() << '\n';
  return out.good() ? 0 : 1;
}

// Rows from JSON-lines files, in any order; a (cell, seed) given twice is an error.
int merge_rows(const std::vector<std::string>& files, std::ostream& out) {
  if (files.empty()) throw invalid_field("FILES", "sweep merge needs at least one rows file");
  SweepAggregator aggregator;
  for (const std::string& path : files) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ApiError(ErrorCode::bad_input, "cannot read " + path, path);
    std::string line;
    for (long long n = 1; std::getline(in, line); ++n) {
      if (line.empty()) continue;
      const std::string at = path + ":" + std::to_string(n);
      if (line.size() > 4096) throw invalid_field(at, "is not a sweep row (over 4096 bytes)");
      json v;
      try {
        v = parse_json(line);
      } catch (const ApiError& e) {
        throw invalid_field(at, std::string("is not a JSON row: ") + e.what());
      }
      const SweepRow row = row_from_json(v, at);
      if (!aggregator.add(row))
        throw invalid_field(at, "repeats cell " + std::to_string(row.cell) + " seed " + std::to_string(row.seed) +
                                    " (a shard given twice?)");
    }
    if (in.bad()) throw ApiError(ErrorCode::bad_input, "cannot read " + path, path);
  }
  out << aggregates_to_json(aggregator.finish()).dump() << '\n';
  return out.good() ? 0 : 1;
}

}  // namespace

int sweep_command(const SweepOptions& o, std::ostream& out, std::ostream& err) {
  return exit_code_of(err, [&] {
    if (o.args.empty()) throw invalid_field("FILE", "is required");
    if (o.args.size() > 1) throw invalid_field("FILE", "one sweep file (or: sweep merge FILES...)");
    return run_sweep_file(o, out, err);
  });
}

int merge_command(const std::vector<std::string>& files, const std::vector<std::string>& sweep_options,
                  std::ostream& out, std::ostream& err) {
  return exit_code_of(err, [&] {
    if (!sweep_options.empty())
      throw invalid_field(sweep_options.front(), "sweep merge takes no options of sweep (it prints the aggregates on standard output)");
    return merge_rows(files, out);
  });
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace quadlab::server
