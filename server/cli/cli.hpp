#pragma once
// The commands of the `quadlab` executable, apart from option parsing (main.cpp). Each returns
// the process exit code: 0 done, 2 bad input (one line "error: <field>: <message>" on err),
// 1 anything else.
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace quadlab::server {

inline constexpr int kExitBadInput = 2;

struct RunOptions {
  std::string scenario;
  std::string spec_path;  // a JSON file merged over the scenario; "-" reads stdin; empty: none
  std::string format = "json";  // json | csv
  bool disturbance = false;     // turn the pushes on
  std::optional<std::uint64_t> seed;
};

// quadlab run: the same result as POST /api/runs.
int run_command(const RunOptions& options, std::ostream& out, std::ostream& err);

// quadlab scenarios: the same JSON as GET /api/scenarios.
int scenarios_command(std::ostream& out);

struct SweepOptions {
  std::vector<std::string> args;  // {FILE}: more is an error
  int jobs = 0;                   // threads; 0: the cores
  std::string shard;              // "i/n": runs [⌊iK/n⌋, ⌊(i+1)K/n⌋) of the K runs; empty: all
  std::string out;                // rows file: JSON lines, or CSV when it ends in .csv; empty: none
  bool progress_terminal = false; // a redrawn bar (stderr is a terminal) or plain lines
};

// quadlab sweep: the aggregates JSON on out, progress on err.
int sweep_command(const SweepOptions& options, std::ostream& out, std::ostream& err);

// quadlab sweep merge FILES...: the aggregates of the rows in FILES (JSON lines), exactly as one
// run over all of them prints. `sweep_options` are the options given to `sweep` itself (like
// --out before `merge`): merge takes none of them, so any is an error naming it.
int merge_command(const std::vector<std::string>& files, const std::vector<std::string>& sweep_options,
                  std::ostream& out, std::ostream& err);
bool stderr_is_terminal();

struct CompareOptions {
  std::string file;              // the comparison document; "-" reads stdin
  std::string format = "table";  // table | json
};

// quadlab compare: the same comparison as POST /api/compare, as a table or its JSON.
int compare_command(const CompareOptions& options, std::ostream& out, std::ostream& err);

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port
  std::string web_root = "web/dist";
  int max_sessions = 32;
  int threads = 64;
  std::string sweep_dir;  // where sweep rows go; empty: the system's temp folder
  std::vector<std::string> allow_hosts;  // further Host names, NAME or NAME:PORT
  std::string token;      // required on every route but /api/health; empty: none (see no_token)
  bool no_token = false;  // serve beyond loopback without a token, as asked
};

// quadlab serve: until SIGINT or SIGTERM.
int serve_command(const ServeOptions& options);

}  // namespace quadlab::server
