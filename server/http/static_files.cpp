#include "static_files.hpp"

#include <fstream>
#include <sstream>
#include <utility>

#include "http_util.hpp"

namespace quadlab::server {

namespace fs = std::filesystem;

namespace {

// httplib has already percent-decoded req.path once, so "%2e%2e/" arrives as "../"; a
// double-encoded "%252e" arrives as "%2e", which names no file. Anything odd is refused outright.
bool safe_segments(std::string_view path) {
  if (path.empty() || path[0] != '/') return false;
  if (path.find('\0') != std::string_view::npos || path.find('\\') != std::string_view::npos) return false;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string_view segment = path.substr(start, end - start);
    if (!segment.empty() && segment[0] == '.') return false;  // "..", ".", ".git", ".env"
    start = end + 1;
  }
  return true;
}

bool inside(const fs::path& root, const fs::path& file) {
  const auto [r, f] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  return r == root.end();
}

std::optional<std::string> read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return std::move(text).str();
}

}  // namespace

std::optional<fs::path> resolve_static(const fs::path& root, std::string_view url_path) {
  if (!safe_segments(url_path)) return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return std::nullopt;
  fs::path file = fs::weakly_canonical(base / fs::path(url_path.substr(1)), ec);
  if (ec || !inside(base, file)) return std::nullopt;  // a symlink pointing out of the root
  if (fs::is_directory(file, ec)) file /= "index.html";
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  return file;
}

std::string_view mime_type(const fs::path& file) {
  static const std::pair<std::string_view, std::string_view> types[] = {
      {".html", "text/html; charset=utf-8"},  {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"}, {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},          {".map", "application/json"},
      {".svg", "image/svg+xml"},              {".png", "image/png"},
      {".jpg", "image/jpeg"},                 {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},                  {".webp", "image/webp"},
      {".ico", "image/x-icon"},               {".wasm", "application/wasm"},
      {".woff", "font/woff"},                 {".woff2", "font/woff2"},
      {".ttf", "font/ttf"},                   {".txt", "text/plain; charset=utf-8"},
      {".csv", "text/csv; charset=utf-8"},
  };
  const std::string ext = file.extension().string();
  for (const auto& [e, type] : types)
    if (e == ext) return type;
  return "application/octet-stream";
}

void register_static_routes(httplib::Server& server, const std::string& web_root) {
  // Every path but /api and /api/...: those are answered (or refused) by the route table.
  server.Get(R"(^(?!/api(/|$)).*)", [root = fs::path(web_root)](const httplib::Request& req, httplib::Response& res) {
    std::error_code ec;
    if (!fs::is_directory(root, ec))
      return send_error(res, ApiError(404, ErrorCode::not_found,
                                      "no web app at " + root.string() +
                                          ": build it (cd web && npm run build) or pass --web-root"));
    const auto file = resolve_static(root, req.path);
    const auto text = file ? read_file(*file) : std::nullopt;
    if (!text) return send_error(res, ApiError(404, ErrorCode::not_found, "no file " + req.path));
    res.set_content(*text, std::string(mime_type(*file)));
  });
}

}  // namespace quadlab::server
