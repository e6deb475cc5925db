// Both providers run on the connection's worker thread, in cpp-httplib's example/ssesvr.cc
// pattern: each call waits (with a timeout) or reads a bounded piece, then writes with no lock held.
#include "sweep_streams.hpp"

#include <string>
#include <vector>

#include "sweep_row_writer.hpp"
#include "sweep_view_codec.hpp"

namespace quadlab::server {

namespace {

using nlohmann::json;

class SweepEventStream {
 public:
  // Takes over the place `gate` gave this stream.
  SweepEventStream(std::shared_ptr<SweepJob> job, StreamGate& gate) : job_(std::move(job)), gate_(gate) {
    job_->streams().fetch_add(1);
  }
  ~SweepEventStream() {
    job_->streams().fetch_sub(1);
    gate_.leave();
  }
  SweepEventStream(const SweepEventStream&) = delete;
  SweepEventStream& operator=(const SweepEventStream&) = delete;

  // One call of the content provider: false ends the response (the client is gone).
  bool pump(httplib::DataSink& sink) {
    std::string out;
    if (first_) out += "retry: 1000\n\n";
    // The first call answers at once: a late subscriber sees the cells so far without waiting.
    const auto until = first_ ? SweepJob::Clock::now() : next_progress_;
    const SweepSnapshot s = job_->wait(seen_, cells_sent_, until);
    for (const CellAggregate& c : s.cells) append_event(out, "cell", labelled_cell(job_->labels(), c).dump());
    cells_sent_ = s.cells_done;
    seen_ = s.version;
    const bool progress_due = first_ || SweepJob::Clock::now() >= next_progress_;
    first_ = false;
    if (finished(s.state)) {
      append_event(out, "progress", sweep_progress_to_json(s).dump());
      json end = sweep_progress_to_json(s);
      end.erase("elapsed_s");
      end.erase("eta_s");
      end["aggregates"] = labelled_aggregates(job_->labels(), job_->snapshot().cells);
      if (s.state == SweepState::failed) end["error"] = s.error;
      append_event(out, "end", end.dump());
      const bool ok = sink.write(out.data(), out.size());
      if (ok) sink.done();
      return ok;
    }
    if (progress_due) {
      append_event(out, "progress", sweep_progress_to_json(s).dump());
      next_progress_ = SweepJob::Clock::now() + kSweepProgressEvery;
    }
    return out.empty() || sink.write(out.data(), out.size());
  }

 private:
  std::shared_ptr<SweepJob> job_;
  StreamGate& gate_;
  bool first_ = true;
  std::uint64_t seen_ = 0;
  std::size_t cells_sent_ = 0;
  SweepJob::Clock::time_point next_progress_ = SweepJob::Clock::now();
};

// The first `extent.rows` rows of the rows file, encoded as asked while they are sent.
class RowsReader {
 public:
  RowsReader(std::shared_ptr<SweepJob> job, bool csv)
      : job_(std::move(job)),
        writer_(csv ? RowsFormat::csv : RowsFormat::json_array),
        file_(job_->rows_path(), job_->flush_rows().rows) {}  // no further: later rows may be half-written

  bool pump(httplib::DataSink& sink) {
    constexpr std::size_t kRowsPerCall = 512;  // about 100 KB of JSON: bounded memory per call
    std::string out;
    if (first_) out += writer_.begin();
    first_ = false;
    // No rows read: the end, or the file went away under us (end with what we have).
    const bool last = !file_.next(rows_, kRowsPerCall) || file_.done();
    for (const SweepRow& row : rows_) writer_.append(out, row);
    if (last) out += writer_.end();
    if (!out.empty() && !sink.write(out.data(), out.size())) return false;
    if (last) sink.done();
    return true;
  }

 private:
  std::shared_ptr<SweepJob> job_;
  SweepRowWriter writer_;
  RowsFileReader file_;
  std::vector<SweepRow> rows_;
  bool first_ = true;
};

}  // namespace

void serve_sweep_events(httplib::Response& res, std::shared_ptr<SweepJob> job, StreamGate& gate) {
  const int open = job->streams().load();
  open_event_stream(res, gate, open, "sweep", [&] { return std::make_shared<SweepEventStream>(std::move(job), gate); });
}

void serve_sweep_rows(httplib::Response& res, std::shared_ptr<SweepJob> job, bool csv) {
  auto reader = std::make_shared<RowsReader>(std::move(job), csv);
  res.set_chunked_content_provider(csv ? "text/csv; charset=utf-8" : "application/json",
                                   [reader](std::size_t, httplib::DataSink& sink) { return reader->pump(sink); });
}

}  // namespace quadlab::server
