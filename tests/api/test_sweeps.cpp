// /api/sweeps: rows and aggregates against the same sweep run in-process, the event stream,
// cancel, bad documents, the solve gate shared with POST /api/runs, and the bounds.
#include <algorithm>
#include <filesystem>
#include <sstream>

#include "raw_socket.hpp"
#include "server_fixture.hpp"
#include "sse.hpp"
#include "sse_reader.hpp"
#include "sweep_codec.hpp"
#include "sweep_pool.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

json hover_base(int horizon) {
  return {{"scenario", "hover"}, {"horizon", horizon}, {"initial_state", {0.3, 0, -0.2, 0, 0.1, 0}},
          {"disturbance", {{"enabled", true}, {"period_steps", 50}, {"magnitude", 0.5}}}};
}

// The HTTP server's sweep settings for these tests: two workers, sharing a gate of two slots.
server::AppConfig sweep_config() {
  auto config = TestServer::default_config();
  config.max_solves = 2;
  config.sweep_jobs = 2;
  return config;
}

// Seeds of a one-cell sweep of hover_base(horizon) that runs about `seconds` on this build (ASan
// runs ~10× slower than Release), measured here rather than guessed.
int seeds_for(double seconds, int horizon) {
  const server::SweepRequest r = server::parse_sweep({{"base", hover_base(horizon)}, {"seeds", 200}});
  server::SweepPoolOptions options;
  options.jobs = 2;
  const auto t0 = Clock::now();
  server::run_sweep_pool(r.sweep, {0, r.sweep.runs()}, options, [](long long, const SweepRow&) {});
  const double per_run = std::chrono::duration<double>(Clock::now() - t0).count() / 200.0;
  return static_cast<int>(std::clamp(seconds / std::max(per_run, 1e-7), 20.0, 100000.0));
}

json post_sweep(httplib::Client& cli, const json& doc, int status = 202) {
  const auto res = post_json(cli, "/api/sweeps", doc);
  EXPECT_TRUE(res);
  if (!res) return nullptr;
  EXPECT_EQ(res->status, status) << res->body.substr(0, 300);
  return body_json(res);
}

json get_sweep(httplib::Client& cli, const std::string& id) {
  return body_json(cli.Get(("/api/sweeps/" + id).c_str()));
}

// Polls the sweep until pred(view) or the timeout; returns the last view.
template <class Pred>
json wait_view(httplib::Client& cli, const std::string& id, Pred pred, std::chrono::seconds timeout = std::chrono::seconds(20)) {
  const auto deadline = Clock::now() + timeout;
  json view = get_sweep(cli, id);
  while (!pred(view) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    view = get_sweep(cli, id);
  }
  return view;
}

bool is_state(const json& v, const char* state) { return v.is_object() && v.value("state", "") == state; }

std::string rows_csv(const std::vector<SweepRow>& rows) {
  std::string csv = server::rows_csv_header();
  for (const SweepRow& r : rows) csv += server::row_to_csv(r);
  return csv;
}

TEST(Sweeps, RowsAndAggregatesEqualTheSameSweepRunInProcess) {
  TestServer server(sweep_config());
  httplib::Client cli = server.client();
  const json doc = {{"base", hover_base(200)},
                    {"grid", {{"controller.R", {{1, 1}, {10, 10}}}, {"model.mass", {0.5, 1.0, 1.5}}}},
                    {"seeds", {3, 7, 11, 12}}};
  const auto res = post_json(cli, "/api/sweeps", doc);
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 202) << res->body;
  const json created = body_json(res);
  const std::string id = created["id"];
  EXPECT_EQ(created["runs"], 24);
  EXPECT_EQ(created["cells"], 6);
  EXPECT_EQ(created["url"], "/api/sweeps/" + id);
  EXPECT_EQ(res->get_header_value("Location"), "/api/sweeps/" + id);
  EXPECT_EQ(created["events_url"], "/api/sweeps/" + id + "/events");
  EXPECT_EQ(created["rows_url"], "/api/sweeps/" + id + "/rows");
  const json view = wait_view(cli, id, [](const json& v) { return is_state(v, "done"); });
  ASSERT_TRUE(is_state(view, "done")) << view.dump();

  // The oracle: the same document through the library, one thread, its own aggregator.
  // Parsed from its text, as the server reads it (seeds are unsigned there, signed in `doc`).
  const server::SweepRequest request = server::parse_sweep(json::parse(doc.dump()));
  std::vector<SweepRow> rows;
  server::SweepPoolOptions one_thread;
  one_thread.jobs = 1;
  server::run_sweep_pool(request.sweep, {0, request.sweep.runs()}, one_thread,
                         [&](long long, const SweepRow& r) { rows.push_back(r); });
  SweepAggregator aggregator(static_cast<int>(request.sweep.seeds.size()));
  for (const SweepRow& r : rows) aggregator.add(r);
  const json want = server::aggregates_to_json(aggregator.finish());

  json want_rows = json::array();
  for (const SweepRow& r : rows) want_rows.push_back(server::row_to_json(r));
  EXPECT_EQ(body_json(cli.Get(("/api/sweeps/" + id + "/rows").c_str())), want_rows);
  const auto csv = cli.Get(("/api/sweeps/" + id + "/rows?format=csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv; charset=utf-8");
  EXPECT_EQ(csv->body, rows_csv(rows));
  const auto by_accept = cli.Get(("/api/sweeps/" + id + "/rows").c_str(), {{"Accept", "text/csv"}});
  ASSERT_TRUE(by_accept);
  EXPECT_EQ(by_accept->body, csv->body);

  EXPECT_EQ(view["done"], 24);
  EXPECT_EQ(view["total"], 24);
  EXPECT_FALSE(view.contains("error")) << "error is a failed sweep's only (docs/API.md)";
  EXPECT_EQ(view["aggregates"]["runs"], want["runs"]);
  ASSERT_EQ(view["aggregates"]["cells"].size(), want["cells"].size());
  for (std::size_t c = 0; c < want["cells"].size(); ++c) {
    json cell = view["aggregates"]["cells"][c];
    EXPECT_EQ(cell["values"], server::cell_values(request, static_cast<int>(c))) << c;
    cell.erase("values");
    EXPECT_EQ(cell, want["cells"][c]) << c;
  }
  EXPECT_EQ(view["axes"], json::parse(R"([{"path": "controller.R", "values": [[1, 1], [10, 10]]},
                                          {"path": "model.mass", "values": [0.5, 1.0, 1.5]}])"));
  expect_error(cli.Get(("/api/sweeps/" + id + "/rows?format=xml").c_str()), 422, "invalid_field", "format");
}

// A sweep's event streams are capped like a session's (8 by default, 2 here): past the cap the
// stream is refused with 503 stream_limit, and the other streams stay open.
TEST(Sweeps, EventStreamsAreCappedPerSweep) {
  auto config = sweep_config();
  config.streams_per_session = 2;
  TestServer server(config);
  httplib::Client cli = server.client();
  const std::string id = post_sweep(cli, {{"base", hover_base(1000)}, {"seeds", 100000}})["id"];
  std::vector<std::unique_ptr<RawSocket>> streams;
  for (int i = 0; i < 3; ++i) {
    streams.push_back(std::make_unique<RawSocket>(server.port()));
    streams.back()->send("GET /api/sweeps/" + id + "/events HTTP/1.1\r\n" + test_host() + "\r\n");
    streams.back()->read_until("\r\n\r\n", std::chrono::seconds(3));
  }
  EXPECT_EQ(streams[0]->status(), 200) << streams[0]->received();
  EXPECT_EQ(streams[1]->status(), 200) << streams[1]->received();
  streams[2]->read_until("}}", std::chrono::seconds(3));
  EXPECT_EQ(streams[2]->status(), 503) << streams[2]->received();
  EXPECT_NE(streams[2]->received().find("\"stream_limit\""), std::string::npos);
  EXPECT_NE(streams[2]->received().find("streams per sweep"), std::string::npos);
  EXPECT_NE(streams[2]->received().find("Retry-After: 5"), std::string::npos);
  EXPECT_EQ(server.app().streams().open(), 2);
  const auto res = cli.Delete(("/api/sweeps/" + id).c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 204);
}

TEST(Sweeps, EventsShowProgressEveryCellAndTheEnd) {
  TestServer server(sweep_config());
  httplib::Client cli = server.client();
  const std::vector<double> masses = {0.6, 0.8, 1.0, 1.2, 1.4, 1.6};
  const int kCells = static_cast<int>(masses.size());
  const int seeds = std::max(4, seeds_for(0.8, 300) / kCells);
  const json created = post_sweep(cli, {{"base", hover_base(300)}, {"grid", {{"model.mass", masses}}}, {"seeds", seeds}});
  const std::string id = created["id"];
  SseReader events(server, "/api/sweeps/" + id + "/events");
  // A late subscriber, once two cells are out, still gets every cell from the first.
  ASSERT_TRUE(events.wait_for([](const auto& evs) { return count(evs, "cell") >= 2 || count(evs, "end") > 0; },
                              std::chrono::seconds(20)));
  SseReader late(server, "/api/sweeps/" + id + "/events");
  ASSERT_TRUE(events.wait_until_ended(std::chrono::seconds(30)));
  ASSERT_TRUE(late.wait_until_ended(std::chrono::seconds(5)));
  EXPECT_EQ(events.status(), 200);

  const auto all = events.events();
  const auto progress = of(all, "progress");
  ASSERT_GE(progress.size(), 2u);
  long long last_done = -1;
  for (const SseEvent& e : progress) {
    const json p = e.json();
    EXPECT_GE(p["done"].get<long long>(), last_done);
    last_done = p["done"];
    EXPECT_EQ(p["total"], kCells * seeds);
    for (const char* key : {"elapsed_s", "eta_s"}) EXPECT_TRUE(p[key].is_number()) << key;
  }
  EXPECT_EQ(last_done, kCells * seeds);
  for (std::size_t i = 1; i < all.size(); ++i)  // progress at least every 250 ms, with slack for CI
    EXPECT_LT(all[i].at - all[i - 1].at, std::chrono::milliseconds(450)) << i << " " << all[i].event;
  for (const auto* reader : {&events, &late}) {
    const auto cells = of(reader->events(), "cell");
    ASSERT_EQ(cells.size(), static_cast<std::size_t>(kCells));
    for (int c = 0; c < kCells; ++c) {
      const json cell = cells[c].json();
      EXPECT_EQ(cell["cell"], c);
      EXPECT_EQ(cell["runs"], seeds);
      EXPECT_EQ(cell["values"]["model.mass"], masses[c]);
    }
    const auto end = of(reader->events(), "end");
    ASSERT_EQ(end.size(), 1u);
    const json e = end[0].json();
    EXPECT_EQ(e["state"], "done");
    EXPECT_EQ(e["done"], kCells * seeds);
    EXPECT_EQ(e["aggregates"]["cells"].size(), static_cast<std::size_t>(kCells));
    EXPECT_EQ(reader->events().back().event, "end");
  }
  EXPECT_EQ(of(events.events(), "end")[0].json()["aggregates"], get_sweep(cli, id)["aggregates"]);
}

TEST(Sweeps, DeleteCancelsAtOnceAndRemovesTheRows) {
  TestServer server(sweep_config());
  httplib::Client cli = server.client();
  const std::string id = post_sweep(cli, {{"base", hover_base(1000)}, {"seeds", 100000}})["id"];
  ASSERT_GT(wait_view(cli, id, [](const json& v) { return v.value("done", 0) > 0; })["done"].get<int>(), 0);
  const std::shared_ptr<server::SweepJob> job = server.app().sweeps().find(id);
  ASSERT_TRUE(job);
  const std::filesystem::path rows = job->rows_path();
  EXPECT_TRUE(std::filesystem::exists(rows));
  EXPECT_EQ(rows.parent_path(), server.app().sweeps().folder());

  const auto t0 = Clock::now();
  const auto res = cli.Delete(("/api/sweeps/" + id).c_str());
  const auto took = Clock::now() - t0;
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 204);
  EXPECT_LT(took, std::chrono::milliseconds(100));
  expect_error(cli.Get(("/api/sweeps/" + id).c_str()), 404, "not_found", nullptr);
  expect_error(cli.Delete(("/api/sweeps/" + id).c_str()), 404, "not_found", nullptr);
  EXPECT_FALSE(std::filesystem::exists(rows));

  // The pool stops before its next runs: no more rows are delivered, and the runner is free.
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  while (server.app().sweeps().running() > 0 && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(server.app().sweeps().running(), 0);
  const server::SweepSnapshot stopped = job->snapshot();
  EXPECT_EQ(stopped.state, server::SweepState::cancelled);
  EXPECT_LT(stopped.done, 100000);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(job->snapshot().done, stopped.done);
}

// quadlab serve --sweep-dir: the rows folder is made under it and removed with the server.
TEST(Sweeps, RowsGoUnderTheSweepDirAndLeaveWithTheServer) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("quadlab-sweep-dir-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path folder;
  {
    auto config = sweep_config();
    config.sweep_dir = dir.string();
    TestServer server(config);
    httplib::Client cli = server.client();
    folder = server.app().sweeps().folder();
    EXPECT_EQ(folder.parent_path(), dir);
    const std::string id = post_sweep(cli, {{"base", hover_base(100)}, {"seeds", 4}})["id"];
    EXPECT_TRUE(is_state(wait_view(cli, id, [](const json& v) { return is_state(v, "done"); }), "done"));
    const std::shared_ptr<server::SweepJob> job = server.app().sweeps().find(id);
    ASSERT_TRUE(job);
    EXPECT_EQ(job->rows_path().parent_path(), folder);
    EXPECT_TRUE(fs::exists(job->rows_path()));
  }
  EXPECT_FALSE(fs::exists(folder));
  fs::remove_all(dir);
}

TEST_F(ServerTest, SweepBadDocumentsAre422NamingTheField) {
  expect_error(post_json(cli_, "/api/sweeps", {{"base", json::object()}, {"seeds", 0}}), 422, "invalid_field", "seeds");
  expect_error(post_json(cli_, "/api/sweeps", {{"seeds", 3}}), 422, "invalid_field", "base");
  expect_error(post_json(cli_, "/api/sweeps", {{"base", json::object()}, {"seeds", 3}, {"grid", {{"model.mass", {1, 2, -1}}}}}),
               422, "invalid_field", "grid[\"model.mass\"][2]");
  expect_error(post_json(cli_, "/api/sweeps", {{"base", {{"horizon", 0}}}, {"seeds", 3}}), 422, "invalid_field",
               "base.horizon");
  expect_error(cli_.Post("/api/sweeps", "{", "application/json"), 400, "bad_json", nullptr);
}

TEST_F(ServerTest, SweepUnknownIdIs404) {
  for (const char* path : {"/api/sweeps/nope", "/api/sweeps/nope/rows", "/api/sweeps/nope/events"})
    expect_error(cli_.Get(path), 404, "not_found", nullptr);
  expect_error(cli_.Delete("/api/sweeps/nope"), 404, "not_found", nullptr);
}

// Every slot of the gate held by sweep workers: a whole run still gets one (a worker yields at
// its next run boundary) instead of a 429.
TEST(Sweeps, RunsAreAnsweredWhileASweepHoldsEverySlot) {
  TestServer server(sweep_config());
  httplib::Client cli = server.client();
  const std::string id = post_sweep(cli, {{"base", hover_base(1000)}, {"seeds", 100000}})["id"];
  server::SolveGate& gate = server.app().solves();
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  while (gate.batch() < gate.limit() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(gate.batch(), gate.limit());
  const long long before = get_sweep(cli, id)["done"];
  for (int i = 0; i < 10; ++i) {
    const auto res = post_json(cli, "/api/runs", {{"horizon", 100}});
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 200) << res->body.substr(0, 200);
  }
  EXPECT_GT(wait_view(cli, id, [&](const json& v) { return v.value("done", 0LL) > before; })["done"].get<long long>(), before);
  EXPECT_TRUE(is_state(get_sweep(cli, id), "running"));
  EXPECT_EQ(cli.Delete(("/api/sweeps/" + id).c_str())->status, 204);
}

TEST(Sweeps, FinishedSweepsAreEvictedAndPastTheCapIs429) {
  auto config = sweep_config();
  config.max_sweeps = 2;
  config.max_running_sweeps = 1;
  std::filesystem::path folder;
  {
    TestServer server(config);
    folder = server.app().sweeps().folder();
    httplib::Client cli = server.client();
    const json small = {{"base", hover_base(50)}, {"seeds", 2}};
    const json long_one = {{"base", hover_base(1000)}, {"seeds", 100000}};
    const std::string a = post_sweep(cli, small)["id"];
    ASSERT_TRUE(is_state(wait_view(cli, a, [](const json& v) { return is_state(v, "done"); }), "done"));
    const std::string b = post_sweep(cli, long_one)["id"];
    const json c_created = post_sweep(cli, long_one);  // evicts a, the one finished sweep
    const std::string c = c_created["id"];
    expect_error(cli.Get(("/api/sweeps/" + a).c_str()), 404, "not_found", nullptr);
    EXPECT_TRUE(is_state(wait_view(cli, b, [](const json& v) { return is_state(v, "running"); }), "running"));
    EXPECT_TRUE(is_state(get_sweep(cli, c), "queued"));  // one runs at a time

    const auto refused = post_json(cli, "/api/sweeps", small);  // both kept ones are unfinished
    expect_error(refused, 429, "too_many_requests", nullptr);
    EXPECT_EQ(refused->get_header_value("Retry-After"), "5");

    EXPECT_EQ(cli.Delete(("/api/sweeps/" + b).c_str())->status, 204);
    EXPECT_TRUE(is_state(wait_view(cli, c, [](const json& v) { return is_state(v, "running"); }), "running"));
    EXPECT_EQ(post_sweep(cli, small).value("state", ""), "queued");
    EXPECT_TRUE(std::filesystem::exists(folder));
  }
  EXPECT_FALSE(std::filesystem::exists(folder));  // removed at shutdown
}

}  // namespace
}  // namespace quadlab::test
