// quadlab compare FILE [--format table|json]: the variants of FILE flown on the same pushes, as
// POST /api/compare flies them; the table as text, or the whole JSON answer.
#include <iostream>

#include "cli.hpp"
#include "cli_io.hpp"
#include "compare_codec.hpp"

namespace quadlab::server {

int compare_command(const CompareOptions& o, std::ostream& out, std::ostream& err) {
  return exit_code_of(err, [&] {
    if (o.format != "table" && o.format != "json") throw invalid_field("--format", "must be table or json");
    const CompareRequest request = parse_compare(read_json_file(o.file, "FILE"));
    std::vector<RunResult> runs;
    for (const CompareVariant& v : request.variants) runs.push_back(run(v.spec));
    if (o.format == "json")
      out << comparison_to_json(request, runs).dump() << '\n';
    else
      out << comparison_table_text(request, runs);
    return out.good() ? 0 : 1;
  });
}

}  // namespace quadlab::server
