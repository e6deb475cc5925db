// GET /api/sessions/{id}/recording: every step of the current run from step 0, the same steps
// the stream delivered (read through the SSE ring, a separate path), in JSON and CSV that agree,
// a new recording after a reset, the bound, and the errors.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "session_helpers.hpp"
#include "sse_reader.hpp"

namespace quadlab::test {
namespace {

std::string recording_path(const std::string& id, const std::string& format = "") {
  return session_path(id) + "/recording" + (format.empty() ? "" : "?format=" + format);
}

json get_recording(httplib::Client& cli, const std::string& id) {
  const auto res = cli.Get(recording_path(id, "json").c_str());
  EXPECT_TRUE(res && res->status == 200) << (res ? res->body : httplib::to_string(res.error()));
  return body_json(res);
}

// The session, paused: its recording no longer moves.
int pause(httplib::Client& cli, const std::string& id) {
  const auto res = command(cli, id, {{"action", "pause"}});
  EXPECT_TRUE(res && res->status == 200);
  return get_view(cli, id)["step"].get<int>();
}

// Every column has `count` entries and n runs 0..count-1.
void expect_contiguous_from_zero(const json& r) {
  const std::size_t count = r["count"].get<std::size_t>();
  for (const char* key : {"n", "t", "z", "u", "z_des"}) ASSERT_EQ(r[key].size(), count) << key;
  for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(r["n"][i].get<std::size_t>(), i);
}

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::istringstream cols(line);
    std::string cell;
    while (std::getline(cols, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

class SessionRecordingTest : public ServerTest {
 protected:
  std::string start(double speed = 2.0) {
    const json view = create_session(cli_, json::object(), speed);
    return view.is_null() ? "nope" : view["id"].get<std::string>();
  }
};

TEST_F(SessionRecordingTest, EveryStepFromZeroAsTheStreamDeliveredIt) {
  const std::string id = start();
  SseReader stream(server_, session_path(id) + "/events");
  ASSERT_TRUE(stream.wait_for([](const SseReader::Events& evs) { return steps_of(evs).size() >= 60; }));
  const int steps = pause(cli_, id);
  ASSERT_TRUE(stream.wait_for([&](const SseReader::Events& evs) { return steps_of(evs).size() >= std::size_t(steps); }));
  const std::vector<json> streamed = steps_of(stream.events());
  stream.stop();

  const json r = get_recording(cli_, id);
  ASSERT_EQ(r["count"], steps);
  EXPECT_EQ(r["total_steps"], steps);
  EXPECT_EQ(r["truncated"], false);
  expect_contiguous_from_zero(r);
  ASSERT_EQ(streamed.size(), std::size_t(steps));
  for (int i = 0; i < steps; ++i) {
    const json& s = streamed[i];
    ASSERT_EQ(s["n"], r["n"][i]) << i;
    EXPECT_EQ(s["t"], r["t"][i]) << i;  // the same shortest round-trip text, so the same doubles
    EXPECT_EQ(s["z"], r["z"][i]) << i;
    EXPECT_EQ(s["u"], r["u"][i]) << i;
    EXPECT_EQ(s["z_des"], r["z_des"][i]) << i;
  }
}

TEST_F(SessionRecordingTest, CsvAndJsonAgree) {
  const std::string id = start();
  ASSERT_TRUE(eventually([&] { return get_view(cli_, id)["step"].get<int>() >= 20; }));
  pause(cli_, id);
  const json r = get_recording(cli_, id);
  const auto res = cli_.Get(recording_path(id, "csv").c_str());
  ASSERT_TRUE(res);
  ASSERT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/csv; charset=utf-8");
  EXPECT_EQ(res->get_header_value("X-Recording-Total-Steps"), std::to_string(r["total_steps"].get<int>()));
  EXPECT_EQ(res->get_header_value("X-Recording-Truncated"), "false");
  // Accept: text/csv asks for the same CSV.
  const auto by_accept = cli_.Get(recording_path(id).c_str(), {{"Accept", "text/csv"}});
  ASSERT_TRUE(by_accept);
  EXPECT_EQ(by_accept->body, res->body);

  const auto rows = csv_rows(res->body);
  ASSERT_EQ(rows.size(), r["count"].get<std::size_t>() + 1);
  std::string header;
  for (const std::string& c : rows[0]) header += (header.empty() ? "" : ",") + c;
  EXPECT_EQ(header, "t,x,vx,y,vy,theta,omega,u1,u2,x_des,vx_des,y_des,vy_des,theta_des,omega_des");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row.size(), 15u) << i;
    const std::size_t n = i - 1;
    std::vector<double> want = {r["t"][n].get<double>()};
    for (const char* key : {"z", "u", "z_des"})
      for (const json& v : r[key][n]) want.push_back(v.get<double>());
    for (std::size_t k = 0; k < 15; ++k) ASSERT_EQ(std::stod(row[k]), want[k]) << "row " << i << " column " << k;
  }
}

TEST_F(SessionRecordingTest, AResetStartsANewRecording) {
  const std::string id = start();
  ASSERT_TRUE(eventually([&] { return get_view(cli_, id)["step"].get<int>() >= 10; }));
  pause(cli_, id);
  const json before = get_recording(cli_, id);
  ASSERT_GE(before["count"].get<int>(), 10);

  ASSERT_EQ(command(cli_, id, {{"action", "reset"}})->status, 200);  // still paused
  json r = get_recording(cli_, id);
  EXPECT_EQ(r["count"], 0);
  EXPECT_EQ(r["total_steps"], 0);
  for (int i = 0; i < 3; ++i) ASSERT_EQ(command(cli_, id, {{"action", "step"}})->status, 200);
  r = get_recording(cli_, id);
  ASSERT_EQ(r["count"], 3);
  expect_contiguous_from_zero(r);
  EXPECT_EQ(r["z"][0], before["z"][0]);  // the initial state again
  EXPECT_EQ(r["t"][0], 0.0);
}

TEST(SessionRecordingBound, PastTheBoundTheFirstStepsAreKeptAndTheRecordingSaysSo) {
  auto config = TestServer::default_config();
  config.sessions.session.record_capacity = 20;
  TestServer server(config);
  httplib::Client cli = server.client();
  const json view = create_session(cli, json::object(), 4.0);
  ASSERT_FALSE(view.is_null());
  const std::string id = view["id"];
  ASSERT_TRUE(eventually([&] { return get_view(cli, id)["step"].get<int>() >= 30; }));
  const int steps = pause(cli, id);

  const json r = get_recording(cli, id);
  EXPECT_EQ(r["count"], 20);
  EXPECT_EQ(r["max_steps"], 20);
  EXPECT_EQ(r["total_steps"], steps);
  EXPECT_EQ(r["truncated"], true);
  expect_contiguous_from_zero(r);
  const auto res = cli.Get(recording_path(id, "csv").c_str());
  ASSERT_TRUE(res);
  EXPECT_EQ(res->get_header_value("X-Recording-Truncated"), "true");
  EXPECT_EQ(csv_rows(res->body).size(), 21u);
}

TEST_F(SessionRecordingTest, ABadFormatIs422AndAnUnknownSessionIs404) {
  const std::string id = start();
  expect_error(cli_.Get(recording_path(id, "xml").c_str()), 422, "invalid_field", "format");
  expect_error(cli_.Get(recording_path("s-nope").c_str()), 404, "not_found", nullptr);
  expect_error(cli_.Get(recording_path("s-nope", "csv").c_str()), 404, "not_found", nullptr);
}

}  // namespace
}  // namespace quadlab::test
