// `quadlab sweep` and `quadlab sweep merge`, through the built binary: determinism across --jobs and
// shards, rows against `quadlab run` (an independent whole run), aggregates recomputed here from
// the rows, and bad sweep files named by field.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

using quadlab::test::CliResult;
using quadlab::test::slurp;

class SweepCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("quadlab-sweep-" + std::to_string(::getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path file(const std::string& name) const { return dir_ / name; }

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }

  CliResult cli(const std::string& args) const { return quadlab::test::run_quadlab(args); }

  fs::path dir_;
};

// 2 × 2 cells × 5 seeds of a short pushed hover.
const char* kSweep = R"({
  "base": {"scenario": "hover", "horizon": 300, "disturbance": {"enabled": true, "magnitude": 1}},
  "grid": {"disturbance.magnitude": [0.5, 2], "controller.R": [[1, 1], [10, 10]]},
  "seeds": 5
})";

std::vector<json> read_rows(const fs::path& p) {
  std::vector<json> rows;
  std::istringstream in(slurp(p));
  for (std::string line; std::getline(in, line);) rows.push_back(json::parse(line));
  return rows;
}

TEST_F(SweepCli, SameSweepGivesIdenticalRowsForAnyJobsAndShards) {
  const fs::path sweep = write("sweep.json", kSweep);
  const CliResult one = cli("sweep " + sweep.string() + " --jobs 1 --out " + file("one.jsonl").string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CliResult two = cli("sweep " + sweep.string() + " --jobs 2 --out " + file("two.jsonl").string());
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(slurp(file("one.jsonl")), slurp(file("two.jsonl")));
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(read_rows(file("one.jsonl")).size(), 20u);

  // 2 and 3 shards: their rows concatenate to the whole file, and merge prints the whole aggregates.
  for (int n : {2, 3}) {
    std::string shards, merge_args;
    for (int i = 0; i < n; ++i) {
      const fs::path rows = file("shard" + std::to_string(i) + ".jsonl");
      const CliResult r = cli("sweep " + sweep.string() + " --jobs 2 --shard " + std::to_string(i) + "/" +
                              std::to_string(n) + " --out " + rows.string());
      ASSERT_EQ(r.exit_code, 0) << r.err;
      shards += slurp(rows);
      merge_args = rows.string() + " " + merge_args;  // in reverse: merge does not care
    }
    EXPECT_EQ(shards, slurp(file("one.jsonl"))) << n << " shards";
    const CliResult merged = cli("sweep merge " + merge_args);
    ASSERT_EQ(merged.exit_code, 0) << merged.err;
    EXPECT_EQ(merged.out, one.out) << n << " shards";
  }
  // Non-terminal progress: plain lines, the last one complete.
  EXPECT_NE(two.err.find("sweep: 20/20 runs (100%)"), std::string::npos) << two.err;
  EXPECT_EQ(two.err.find('\r'), std::string::npos);
}

TEST_F(SweepCli, RowsAreWholeRunsAndAggregatesAreTheirOrderStatistics) {
  const fs::path sweep = write("sweep.json", kSweep);
  const CliResult r = cli("sweep " + sweep.string() + " --out " + file("rows.jsonl").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<json> rows = read_rows(file("rows.jsonl"));
  ASSERT_EQ(rows.size(), 20u);

  // Cells are row-major over the sorted paths, the last (disturbance.magnitude) fastest: cell 1 is
  // R = [1, 1] with magnitude 2. Its seed-4 row is `quadlab run` of that spec with --seed 4.
  const json& row = rows[1 * 5 + 3];
  ASSERT_EQ(row["cell"], 1);
  ASSERT_EQ(row["seed"], 4);
  write("cell1.json", R"({"horizon": 300, "controller": {"R": [1, 1]}, "disturbance": {"magnitude": 2}})");
  const CliResult run = cli("run hover --disturbance --seed 4 --spec " + file("cell1.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json metrics = json::parse(run.out)["metrics"];
  EXPECT_EQ(row["cost"].get<double>(), metrics["cost"].get<double>());
  EXPECT_EQ(row["max_position_error"].get<double>(), metrics["max_position_error"].get<double>());
  EXPECT_EQ(row["rms_position_error"].get<double>(), metrics["rms_position_error"].get<double>());
  EXPECT_EQ(row["max_abs_u"].get<double>(),
            std::max(std::abs(metrics["u_min_seen"].get<double>()), std::abs(metrics["u_max_seen"].get<double>())));
  EXPECT_EQ(row["saturated_steps"], metrics["saturated_steps"]);

  // Aggregates, recomputed here from the rows: mean, nearest-rank p50/p95 (5 seeds: 3rd and 5th
  // smallest), max, success rate.
  const json agg = json::parse(r.out);
  EXPECT_EQ(agg["runs"], 20);
  ASSERT_EQ(agg["cells"].size(), 4u);
  for (int c = 0; c < 4; ++c) {
    const json& cell = agg["cells"][c];
    EXPECT_EQ(cell["cell"], c);
    EXPECT_EQ(cell["runs"], 5);
    for (const char* metric : {"cost", "final_error", "max_abs_u"}) {
      std::vector<double> v;
      for (int s = 0; s < 5; ++s) v.push_back(rows[c * 5 + s][metric].get<double>());
      double sum = 0;
      for (double x : v) sum += x;  // seeds 1..5 are already in seed order
      std::sort(v.begin(), v.end());
      EXPECT_EQ(cell[metric]["mean"].get<double>(), sum / 5) << c << " " << metric;
      EXPECT_EQ(cell[metric]["p50"].get<double>(), v[2]) << c << " " << metric;
      EXPECT_EQ(cell[metric]["p95"].get<double>(), v[4]) << c << " " << metric;
      EXPECT_EQ(cell[metric]["max"].get<double>(), v[4]) << c << " " << metric;
    }
    int successes = 0;
    for (int s = 0; s < 5; ++s) {
      const json& row_cs = rows[c * 5 + s];
      const bool success = !row_cs["lost"].get<bool>() && row_cs["final_error"].get<double>() < 0.1;
      EXPECT_EQ(row_cs["success"].get<bool>(), success);
      successes += success;
    }
    EXPECT_EQ(cell["success_rate"].get<double>(), successes / 5.0);
  }
}

TEST_F(SweepCli, CsvRowsHaveAHeaderAndOneLinePerRun) {
  const fs::path sweep = write("sweep.json", R"({"base": {"horizon": 50}, "seeds": [7, 3]})");
  const CliResult r = cli("sweep " + sweep.string() + " --out " + file("rows.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = slurp(file("rows.csv"));
  EXPECT_EQ(csv.rfind("cell,seed,cost,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("\n0,7,"), std::string::npos);
  EXPECT_NE(csv.find("\n0,3,"), std::string::npos);
}

TEST_F(SweepCli, BadSweepsAreOneLineErrorsNamingTheField) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"base": {}, "grid": {"controller.Qx": [1]}, "seeds": 2})", R"(grid["controller.Qx"])"},
      {R"({"base": {}, "grid": {"controller.R": [[1, 1], [1, 0]]}, "seeds": 2})", R"(grid["controller.R"][1])"},
      {R"({"base": {}, "grid": {"model.mass": [1, -1]}, "seeds": 2})", R"(grid["model.mass"][1])"},
      {R"({"base": {}, "grid": {"controller.Q[6]": [1]}, "seeds": 2})", R"(grid["controller.Q[6]"])"},
      {R"({"base": {}, "grid": {"controller..Q": [1]}, "seeds": 2})", R"(grid["controller..Q"])"},
      {R"({"base": {}, "grid": {"model.mass": []}, "seeds": 2})", R"(grid["model.mass"])"},
      {R"({"base": {}, "grid": {"disturbance.seed": [1, 2]}, "seeds": 2})", R"(grid["disturbance.seed"])"},
      {R"({"base": {"horizon": 0}, "seeds": 2})", "base.horizon"},
      {R"({"base": {"controller": {"R": [1, -1]}}, "seeds": 2})", "base.controller.R[1]"},
      {R"({"base": {}, "seeds": 0})", "seeds"},
      {R"({"base": {}, "seeds": [1, 2, 1]})", "seeds[2]"},
      {R"({"base": {}, "seeds": 100001})", "seeds"},
      {R"({"base": {"horizon": 100000}, "seeds": 20000})", "seeds"},  // 2·10⁹ steps
      {R"({"base": {}, "grid": {"model.mass": [1,2,3,4,5,6,7,8,9,10], "model.arm": [1,2,3,4,5,6,7,8,9,10],
                                  "model.inertia": [1,2,3,4,5,6,7,8,9,10], "model.dt": [0.001,0.002,0.003,0.004,0.005,0.006,0.007,0.008,0.009,0.01,0.011]},
          "seeds": 1})", "grid"},
      {R"({"base": {}, "seeds": 2, "colour": 1})", "colour"},
      {R"({"seeds": 2})", "base"},
  };
  for (const auto& [text, field] : cases) {
    const fs::path sweep = write("bad.json", text);
    const CliResult r = cli("sweep " + sweep.string());
    EXPECT_EQ(r.exit_code, 2) << text << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << text;
    EXPECT_EQ(r.err.rfind(std::string("error: ") + field + ": ", 0), 0u) << text << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const fs::path ok = write("ok.json", R"({"base": {"horizon": 10}, "seeds": 2})");
  const CliResult shard = cli("sweep " + ok.string() + " --shard 4/4");
  EXPECT_EQ(shard.err.rfind("error: --shard: ", 0), 0u) << shard.err;
}

TEST_F(SweepCli, MergeRefusesARowGivenTwiceAndRowsThatAreNotRows) {
  const fs::path sweep = write("sweep.json", R"({"base": {"horizon": 50}, "seeds": 3})");
  ASSERT_EQ(cli("sweep " + sweep.string() + " --out " + file("rows.jsonl").string()).exit_code, 0);
  const CliResult twice = cli("sweep merge " + file("rows.jsonl").string() + " " + file("rows.jsonl").string());
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_NE(twice.err.find("rows.jsonl:1: repeats cell 0 seed 1"), std::string::npos) << twice.err;
  const fs::path bad = write("bad.jsonl", "{\"cell\": 0}\n");
  const CliResult r = cli("sweep merge " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.jsonl:1.seed: is required"), std::string::npos) << r.err;
}

}  // namespace

namespace {

// merge is a subcommand of its own (issue 29): its --help shows its options, not sweep's, and
// sweep's options are refused by name instead of ignored, given after merge or before it.
TEST_F(SweepCli, MergeHasItsOwnOptionsAndRefusesSweeps) {
  const fs::path sweep = write("sweep.json", R"({"base": {"horizon": 20}, "seeds": 2})");
  const std::string rows = file("rows.jsonl").string();
  ASSERT_EQ(cli("sweep " + sweep.string() + " --out " + rows).exit_code, 0);

  const CliResult help = cli("sweep merge --help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  EXPECT_NE(help.out.find("merge"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find("--shard"), std::string::npos) << help.out;
  EXPECT_EQ(help.out.find("--out"), std::string::npos) << help.out;

  for (const std::string& args : {"sweep merge " + rows + " --out " + file("x").string(),
                                  "sweep --out " + file("x").string() + " merge " + rows,
                                  "sweep --shard 0/2 merge " + rows}) {
    SCOPED_TRACE(args);
    const CliResult r = cli(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(r.err.rfind("error: --", 0), 0u) << r.err;
    EXPECT_TRUE(r.err.find("--out") != std::string::npos || r.err.find("--shard") != std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(file("x")));
  }
  const CliResult none = cli("sweep merge");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err.rfind("error: files: ", 0), 0u) << none.err;
}

}  // namespace
