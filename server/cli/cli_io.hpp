#pragma once
// Reading the CLI's input files, shared by its commands.
#include <string>

#include <nlohmann/json.hpp>

namespace quadlab::server {

// The JSON document in file `path` ("-": stdin; empty: {}), at most kMaxDocumentBytes. Throws
// ApiError naming `option` for an unreadable file or text that is not JSON.
nlohmann::json read_json_file(const std::string& path, const std::string& option = "--spec");

}  // namespace quadlab::server
