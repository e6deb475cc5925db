#pragma once
// The built web app, served from one folder: "/" is index.html, a folder is its index.html, and
// nothing outside the folder is reachable (no "..", no dot-files, no symlinks out). The build
// writes .br and .gz beside each text asset (web/vite.config.js); those are sent as they are.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "httplib_include.hpp"

namespace quadlab::server {

// The file a decoded URL path names under `root`, or nullopt (missing, outside, or hidden).
std::optional<std::filesystem::path> resolve_static(const std::filesystem::path& root, std::string_view url_path);

// What is sent for a file: its precompressed .br or .gz beside it when the client accepts that
// coding (br first), else the file itself (coding ""). nullopt when the file cannot be read.
struct StaticVariant {
  std::filesystem::path path;
  std::string coding;  // the Content-Encoding: "br", "gzip" or ""
  std::uintmax_t size = 0;
};
std::optional<StaticVariant> choose_variant(const std::filesystem::path& file, std::string_view accept_encoding);

// Whether an Accept-Encoding value accepts `coding` (names compared case-insensitively; q=0 refuses).
bool accepts_coding(std::string_view accept_encoding, std::string_view coding);

// MIME type by extension; application/octet-stream when unknown.
std::string_view mime_type(const std::filesystem::path& file);

// GET every non-/api path. Register last: httplib tries GET routes in order.
void register_static_routes(httplib::Server& server, const std::string& web_root);

}  // namespace quadlab::server
