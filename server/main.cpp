// quadlab: run a scenario, a comparison or a sweep, print the scenarios, or serve the HTTP API and the web app.
// Parsing only; the commands live in cli.cpp and serve.cpp.
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "parse_error.hpp"
#include "version.hpp"

namespace {

// The options of `app` given on the command line, by their long names.
std::vector<std::string> given_options(const CLI::App& app) {
  std::vector<std::string> given;
  for (const CLI::Option* o : app.get_options())
    if (o->count() > 0 && !o->get_lnames().empty()) given.push_back("--" + o->get_lnames().front());
  return given;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quadlab::server;
  CLI::App app{"quadlab: a planar-quadrotor control lab"};
  app.set_version_flag("--version", version());
  app.require_subcommand(1);

  RunOptions run;
  std::uint64_t seed = 0;
  CLI::App* run_cmd = app.add_subcommand("run", "Plan and fly a scenario; print the result");
  run_cmd->add_option("scenario", run.scenario, "hover, circle, circle_pi4, vertical or flip")->required();
  run_cmd->add_option("--spec", run.spec_path, "A JSON spec merged over the scenario's defaults ('-': stdin)");
  run_cmd->add_option("--format", run.format, "json or csv")->capture_default_str();
  run_cmd->add_flag("--disturbance", run.disturbance, "Turn the random pushes on");
  CLI::Option* seed_opt =
      run_cmd->add_option("--seed", seed, "Seed of the pushes (disturbance.seed), in [0, 2^64)")->check(seed_validator());

  app.add_subcommand("scenarios", "Print every scenario's default spec (as GET /api/scenarios)");

  SweepOptions sweep;
  CLI::App* sweep_cmd = app.add_subcommand("sweep", "Run a Monte-Carlo sweep (FILE), or merge shards' rows (merge FILES...)");
  sweep_cmd->add_option("file", sweep.args, "The sweep document ('-': stdin)");
  sweep_cmd->add_option("--jobs,-j", sweep.jobs, "Threads (0: the cores)")->capture_default_str()->check(CLI::Range(0, 1024));
  sweep_cmd->add_option("--shard", sweep.shard, "Run shard i of n (i/n, 0-based) of the runs");
  sweep_cmd->add_option("--out", sweep.out, "Write the rows here: JSON lines, or CSV if it ends in .csv");
  std::vector<std::string> merge_files;
  CLI::App* merge_cmd = sweep_cmd->add_subcommand("merge", "Print the aggregates of shards' rows (JSON lines, any order)");
  merge_cmd->add_option("files", merge_files, "The shards' rows files (JSON lines, as sweep writes them)")->required();

  CompareOptions compare;
  CLI::App* compare_cmd = app.add_subcommand("compare", "Fly variants of a spec on the same pushes (FILE); print a table");
  compare_cmd->add_option("file", compare.file, "The comparison: {\"base\": spec, \"variants\": [...]} ('-': stdin)")->required();
  compare_cmd->add_option("--format", compare.format, "table or json")->capture_default_str();

  ServeOptions serve;
  CLI::App* serve_cmd = app.add_subcommand("serve", "Serve the HTTP API and the web app");
  serve_cmd->add_option("--host", serve.host, "Address to bind (loopback unless told)")->capture_default_str();
  serve_cmd->add_option("--port", serve.port, "Port (0: any free port)")->capture_default_str()->check(CLI::Range(0, 65535));
  serve_cmd->add_option("--web-root", serve.web_root, "The built web app")->capture_default_str();
  serve_cmd->add_option("--max-sessions", serve.max_sessions, "Live-session limit")->capture_default_str()->check(CLI::Range(1, 1024));
  serve_cmd->add_option("--threads", serve.threads, "Worker threads")->capture_default_str()->check(CLI::Range(1, 1024));
  serve_cmd->add_option("--sweep-dir", serve.sweep_dir, "Folder for sweep rows (default: the temp folder)");
  serve_cmd->add_option("--allow-host", serve.allow_hosts, "Another name of this server, NAME or NAME:PORT (a proxy's public name); repeatable");
  CLI::Option* token_opt = serve_cmd->add_option("--token", serve.token,
      "Require this token (Authorization: Bearer, or the cookie /?token= sets); generated when binding beyond loopback")
      ->envname("QUADLAB_TOKEN");
  serve_cmd->add_flag("--no-token", serve.no_token, "Serve beyond loopback without a token")->excludes(token_opt);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << parse_error_line(e) << '\n';
    return kExitBadInput;
  }
  if (*run_cmd) {
    if (*seed_opt) run.seed = seed;
    return run_command(run, std::cout, std::cerr);
  }
  if (*serve_cmd) return serve_command(serve);
  if (*compare_cmd) return compare_command(compare, std::cout, std::cerr);
  if (*sweep_cmd) {
    if (*merge_cmd) return merge_command(merge_files, given_options(*sweep_cmd), std::cout, std::cerr);
    sweep.progress_terminal = stderr_is_terminal();
    return sweep_command(sweep, std::cout, std::cerr);
  }
  return scenarios_command(std::cout);
}
