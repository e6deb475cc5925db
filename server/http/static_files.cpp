#include "static_files.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <memory>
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

// A file sent as it is on disk, from a content provider of known length: httplib compresses only
// bodies set in memory, so a precompressed file is not compressed again, and nothing is buffered.
void send_file(httplib::Response& res, const fs::path& file, std::uintmax_t size, const std::string& type) {
  if (size == 0) return res.set_content("", type);
  auto in = std::make_shared<std::ifstream>(file, std::ios::binary);
  res.set_content_provider(static_cast<std::size_t>(size), type,
                           [in](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             char buf[16384];
                             in->seekg(static_cast<std::streamoff>(offset));
                             const auto n = static_cast<std::streamsize>(std::min(length, sizeof buf));
                             in->read(buf, n);
                             return in->gcount() > 0 && sink.write(buf, static_cast<std::size_t>(in->gcount()));
                           });
}

bool has_precompressed(const fs::path& file) {
  std::error_code ec;
  return fs::exists(fs::path(file) += ".br", ec) || fs::exists(fs::path(file) += ".gz", ec);
}

// Vite names the files under assets/ by their content's hash: a new build gives new names, so a
// browser may keep them for good. index.html (which names them) is asked for again each time.
bool hashed_asset(std::string_view url_path) { return url_path.rfind("/assets/", 0) == 0; }

// What `/` answers without a web app: where it was looked for (a relative root is taken from the
// server's working folder), and how to build one.
std::string no_web_app(const fs::path& root) {
  return "no web app at " + root.string() + (root.is_relative() ? " (relative to the working folder)" : "") +
         ": build it (cd web && npm ci && npm run build) or pass --web-root";
}

}  // namespace

bool accepts_coding(std::string_view accept_encoding, std::string_view coding) {
  while (!accept_encoding.empty()) {
    const std::size_t comma = accept_encoding.find(',');
    std::string_view item = accept_encoding.substr(0, comma);
    accept_encoding = comma == std::string_view::npos ? std::string_view() : accept_encoding.substr(comma + 1);
    const std::size_t semi = item.find(';');
    std::string_view name = item.substr(0, semi);
    while (!name.empty() && name.front() == ' ') name.remove_prefix(1);
    while (!name.empty() && name.back() == ' ') name.remove_suffix(1);
    const bool same = name == "*" || (name.size() == coding.size() &&
                      std::equal(name.begin(), name.end(), coding.begin(),
                                 [](char a, char b) { return std::tolower(a) == std::tolower(b); }));
    if (!same) continue;
    if (semi == std::string_view::npos) return true;
    // "q=0", "q=0.0", "q=0.000" refuse the coding; any other weight accepts it.
    std::string_view params = item.substr(semi + 1);
    while (!params.empty() && params.front() == ' ') params.remove_prefix(1);
    if (params.rfind("q=", 0) != 0 && params.rfind("Q=", 0) != 0) return true;
    params.remove_prefix(2);
    return params.find_first_not_of("0. ") != std::string_view::npos;
  }
  return false;
}

std::optional<StaticVariant> choose_variant(const fs::path& file, std::string_view accept_encoding) {
  std::error_code ec;
  for (const auto& [coding, suffix] : {std::pair{"br", ".br"}, std::pair{"gzip", ".gz"}}) {
    if (!accepts_coding(accept_encoding, coding)) continue;
    fs::path compressed = file;
    compressed += suffix;
    const std::uintmax_t size = fs::file_size(compressed, ec);
    if (!ec && fs::is_regular_file(compressed, ec)) return StaticVariant{compressed, coding, size};
  }
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) return std::nullopt;
  return StaticVariant{file, "", size};
}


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
      return send_error(res, ApiError(ErrorCode::not_found, no_web_app(root)));
    const auto file = resolve_static(root, req.path);
    const auto variant = file ? choose_variant(*file, req.get_header_value("Accept-Encoding")) : std::nullopt;
    if (!variant) return send_error(res, ApiError(ErrorCode::not_found, "no file " + req.path));
    if (!variant->coding.empty()) res.set_header("Content-Encoding", variant->coding);
    if (has_precompressed(*file)) res.set_header("Vary", "Accept-Encoding");  // caches keep one per coding
    res.set_header("Cache-Control", hashed_asset(req.path) ? "public, max-age=31536000, immutable" : "no-cache");
    send_file(res, variant->path, variant->size, std::string(mime_type(*file)));
  });
}

}  // namespace quadlab::server
