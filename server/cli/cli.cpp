#include "cli.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>

#include "api_error.hpp"
#include "cli_io.hpp"
#include "json_parse.hpp"
#include "quadlab/run.hpp"
#include "quadlab/scenarios.hpp"
#include "result_codec.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

using nlohmann::json;

namespace {

// At most kMaxDocumentBytes, like a request body: /dev/zero or a log file is not read whole.
std::string read_bounded(std::istream& in, const std::string& path, const std::string& option) {
  std::string text(kMaxDocumentBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw ApiError(ErrorCode::bad_input, "cannot read " + path, option);
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxDocumentBytes)
    throw ApiError(ErrorCode::bad_input, path + " is over " + std::to_string(kMaxDocumentBytes) + " bytes", option);
  return text;
}

}  // namespace

json read_json_file(const std::string& path, const std::string& option) {
  if (path.empty()) return json::object();
  std::ifstream file;
  if (path != "-") {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw ApiError(ErrorCode::bad_input, path + " is a directory", option);
    file.open(path, std::ios::binary);
    if (!file) throw ApiError(ErrorCode::bad_input, "cannot read " + path, option);
  }
  const std::string text = read_bounded(path == "-" ? std::cin : file, path, option);
  try {
    return parse_json(text);
  } catch (const ApiError& e) {
    if (e.code != ErrorCode::bad_json) throw;
    throw ApiError(ErrorCode::bad_json, e.what(), option);
  }
}

namespace {

// The positional scenario is the one flown: a spec file naming another is a conflict, not an
// override (the file would otherwise win silently).
void check_same_scenario(const RunOptions& o, const json& file) {
  const auto it = file.is_object() ? file.find("scenario") : file.end();
  if (it == file.end() || (it->is_string() && it->get<std::string>() == o.scenario)) return;
  throw invalid_field("scenario", "--spec names " + it->dump() + " but the command line " + o.scenario +
                                      "; drop one (or make them the same)");
}

// Scenario defaults, then the spec file, then the flags: each merge is validated.
Spec resolve(const RunOptions& o) {
  const auto base = scenario_spec(o.scenario);
  if (!base) return spec_from_json({{"scenario", o.scenario}});  // throws, naming "scenario"
  const json file = read_json_file(o.spec_path);
  check_same_scenario(o, file);
  Spec spec = merge_spec(*base, file);
  json flags = json::object();
  if (o.disturbance) flags["disturbance"]["enabled"] = true;
  if (o.seed) flags["disturbance"]["seed"] = *o.seed;
  return merge_spec(spec, flags);
}

}  // namespace

int run_command(const RunOptions& o, std::ostream& out, std::ostream& err) {
  return exit_code_of(err, [&] {
    if (o.format != "json" && o.format != "csv") throw invalid_field("--format", "must be json or csv");
    const Spec spec = resolve(o);
    if (o.seed && !spec.disturbance.enabled)  // a seed alone changes nothing: say so, and fly
      err << "warning: --seed: the pushes are off, so the seed has no effect (add --disturbance)\n";
    const RunResult result = run(spec);
    if (o.format == "csv")
      out << result_to_csv(result);
    else
      out << result_to_json(spec, result).dump() << '\n';
    return out.good() ? 0 : 1;
  });
}

int scenarios_command(std::ostream& out) {
  out << scenarios_to_json().dump(2) << '\n';
  return 0;
}

}  // namespace quadlab::server
