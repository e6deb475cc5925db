// Each error code's status is said once, in api_error.hpp's kErrorStatuses; docs/API.md's
// "Errors" table and the OpenAPI responses must say the same.
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "api_error.hpp"
#include "route_table.hpp"
#include "server_fixture.hpp"

namespace quadlab::test {
namespace {

using nlohmann::json;
using server::ErrorStatus;
using server::kErrorStatuses;

// The table's status column as the docs write it.
std::string status_text(const ErrorStatus& e) {
  if (e.cli_only) return "—";
  return e.status == 0 ? "other" : std::to_string(e.status);
}

// {status, code} of each row of docs/API.md's table under "| status | code | when |".
std::vector<std::pair<std::string, std::string>> doc_error_rows() {
  std::ifstream file(QUADLAB_API_DOC);
  std::string line;
  while (std::getline(file, line) && line.rfind("| status | code | when |", 0) != 0) {}
  std::getline(file, line);  // |---|---|---|
  std::vector<std::pair<std::string, std::string>> rows;
  while (std::getline(file, line) && line.rfind("| ", 0) == 0) {
    std::vector<std::string> cells;
    std::stringstream in(line.substr(2));
    for (std::string cell; std::getline(in, cell, '|') && cells.size() < 2;) cells.push_back(cell);
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" `"));
      s.erase(s.find_last_not_of(" `") + 1);
      return s;
    };
    rows.emplace_back(trim(cells.at(0)), trim(cells.at(1)));
  }
  return rows;
}

TEST(ApiDoc, ErrorTableIsTheStatusTable) {
  std::vector<std::pair<std::string, std::string>> expected;
  for (const ErrorStatus& e : kErrorStatuses) expected.emplace_back(status_text(e), std::string(name_of(e.code)));
  EXPECT_EQ(doc_error_rows(), expected) << "docs/API.md \"Errors\": one row per code, in kErrorStatuses' order";
}

// Every status the server can send is a response of every operation that can answer it.
TEST_F(ServerTest, OpenApiListsEveryErrorStatus) {
  const auto res = cli_.Get("/api/openapi.json");
  ASSERT_TRUE(res);
  const json doc = body_json(res);
  for (const server::Route& r : server::api_routes()) {
    std::string method(r.method);
    for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const json& responses = doc["paths"][std::string(r.path)][method]["responses"];
    std::set<std::string> keys;
    for (const auto& [key, value] : responses.items()) keys.insert(key);
    for (const ErrorStatus& e : kErrorStatuses) {
      if (e.cli_only) continue;
      const bool exempt = (e.code == server::ErrorCode::unauthorized && r.path == "/api/health") ||
                          (e.code == server::ErrorCode::unsupported_media_type && r.request.empty());
      const std::string key = e.status == 0 ? "default" : std::to_string(e.status);
      EXPECT_EQ(keys.count(key), exempt ? keys.count(key) : 1u) << r.method << " " << r.path << " lacks " << key;
      if (keys.count(key)) {
        const std::string description = responses[key]["description"];
        EXPECT_EQ(description.find(std::string(name_of(e.code)) + ": ") != std::string::npos, !exempt)
            << r.method << " " << r.path << " " << key << ": " << description;
      }
    }
  }
}

}  // namespace
}  // namespace quadlab::test
