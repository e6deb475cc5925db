// A sweep row's encodings, all made from kSweepRowFields (sweep_row_fields.hpp): the JSON object,
// its reader, the CSV columns and the OpenAPI SweepRow schema name the same 12 fields in one order.
#include <cmath>
#include <string>
#include <vector>

#include "server_fixture.hpp"
#include "sweep_codec.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;

SweepRow sample_row() {
  SweepRow r;
  r.cell = 3;
  r.seed = 4294967301ull;
  r.cost = INFINITY;  // a run that blew up
  r.max_position_error = 0.25;
  r.rms_position_error = 0.125;
  r.max_abs_u = 6;
  r.saturated_steps = 7;
  r.final_error = 0.5;
  r.lost = true;
  r.status = SolveStatus::max_iterations;
  r.iterations = 40;
  return r;
}

TEST(SweepRows, JsonAndCsvSayTheSameFields) {
  const SweepRow r = sample_row();
  const json j = server::row_to_json(r);
  EXPECT_EQ(j.dump(), R"({"cell":3,"cost":null,"final_error":0.5,"iterations":40,"lost":true,"max_abs_u":6.0,)"
                      R"("max_position_error":0.25,"rms_position_error":0.125,"saturated_steps":7,)"
                      R"("seed":4294967301,"status":"max_iterations","success":false})");
  EXPECT_EQ(server::row_from_json(j, "rows[0]"), r);
  EXPECT_EQ(server::rows_csv_header(),
            "cell,seed,cost,max_position_error,rms_position_error,max_abs_u,saturated_steps,final_error,lost,success,"
            "status,iterations\n");
  EXPECT_EQ(server::row_to_csv(r), "3,4294967301,inf,0.25,0.125,6,7,0.5,true,false,max_iterations,40\n");
}

TEST(SweepRows, TheReaderNamesTheField) {
  const auto field_of = [](json j) {
    try {
      server::row_from_json(j, "row");
    } catch (const server::ApiError& e) {
      return e.field;
    }
    return std::string("(accepted)");
  };
  const json good = server::row_to_json(sample_row());
  json extra = good;
  extra["bogus"] = 1;
  EXPECT_EQ(field_of(extra), "row.bogus");
  json missing = good;
  missing.erase("iterations");
  EXPECT_EQ(field_of(missing), "row.iterations");
  json negative = good;
  negative["cell"] = -1;
  EXPECT_EQ(field_of(negative), "row.cell");
  json wrong = good;
  wrong["status"] = "nope";
  EXPECT_EQ(field_of(wrong), "row.status");
}

TEST_F(ServerTest, TheSchemaSaysTheCsvColumns) {
  const auto res = cli_.Get("/api/openapi.json");
  ASSERT_TRUE(res);
  const json row = body_json(res)["components"]["schemas"]["SweepRow"];
  std::string columns;
  for (const json& name : row["required"]) columns += (columns.empty() ? "" : ",") + name.get<std::string>();
  EXPECT_EQ(columns + "\n", server::rows_csv_header());
  EXPECT_EQ(row["properties"].size(), row["required"].size());
  EXPECT_EQ(row["properties"]["cost"]["type"], json({"number", "null"}));
  EXPECT_EQ(row["properties"]["seed"]["type"], "integer");
  EXPECT_EQ(row["properties"]["lost"]["type"], "boolean");
  EXPECT_EQ(row["properties"]["status"]["enum"].size(), names_of<SolveStatus>().size());
}

}  // namespace
}  // namespace quadlab::test
