#pragma once
// The built web app, served from one folder: "/" is index.html, a folder is its index.html, and
// nothing outside the folder is reachable (no "..", no dot-files, no symlinks out).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "httplib_include.hpp"

namespace quadlab::server {

// The file a decoded URL path names under `root`, or nullopt (missing, outside, or hidden).
std::optional<std::filesystem::path> resolve_static(const std::filesystem::path& root, std::string_view url_path);

// MIME type by extension; application/octet-stream when unknown.
std::string_view mime_type(const std::filesystem::path& file);

// GET every non-/api path. Register last: httplib tries GET routes in order.
void register_static_routes(httplib::Server& server, const std::string& web_root);

}  // namespace quadlab::server
