#pragma once
// Runs the built `quadlab` binary (QUADLAB_CLI_PATH) as a user's shell would: the CLI tests'
// one way to call it.
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace quadlab::test {

struct CliResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

// `quadlab <args>` with `stdin_text` on standard input, in a folder of its own (removed after).
inline CliResult run_quadlab(const std::string& args, const std::string& stdin_text = "") {
  namespace fs = std::filesystem;
  static std::atomic<int> calls{0};
  const fs::path dir =
      fs::temp_directory_path() / ("quadlab-cli-" + std::to_string(::getpid()) + "-" + std::to_string(calls++));
  fs::create_directories(dir);
  std::ofstream(dir / "in", std::ios::binary) << stdin_text;
  const std::string command = std::string(QUADLAB_CLI_PATH) + " " + args + " < " + (dir / "in").string() + " > " +
                              (dir / "out").string() + " 2> " + (dir / "err").string();
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  fs::remove_all(dir);
  return r;
}

}  // namespace quadlab::test
