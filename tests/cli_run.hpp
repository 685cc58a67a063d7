// Running the built `sliver` binary from a test: exit code, stdout and stderr captured through files
// in a per-process scratch directory (so parallel test executables never share a file).
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace sliver_test {

struct CliRun {
  int code;
  std::string out, err;
};

// The scratch directory lives as long as the test process: it is removed at exit, so test runs
// leave nothing behind in the temporary directory.
class CliScratchDir {
 public:
  CliScratchDir() : path_(std::filesystem::temp_directory_path() / ("sliver_cli_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~CliScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  CliScratchDir(const CliScratchDir&) = delete;
  CliScratchDir& operator=(const CliScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::filesystem::path cli_scratch_dir() {
  static const CliScratchDir dir;
  return dir.path();
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes `text` to a fresh file in the scratch directory and returns its path.
inline std::string write_scratch_file(const std::string& text, const std::string& extension = ".json") {
  static int counter = 0;
  const auto p = cli_scratch_dir() / ("file" + std::to_string(counter++) + extension);
  std::ofstream(p) << text;
  return p.string();
}

// `sliver ARGS` (ARGS as the shell reads them).
inline CliRun run_sliver(const std::string& args) {
  static int counter = 0;
  const std::string id = std::to_string(counter++);
  const auto out = cli_scratch_dir() / ("out" + id), err = cli_scratch_dir() / ("err" + id);
  const std::string cmd = std::string("'") + SLIVER_BINARY + "' " + args + " > '" + out.string() + "' 2> '" +
                          err.string() + "'";
  const int status = std::system(cmd.c_str());
  return CliRun{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

// Exactly one line, newline-terminated (the shape of sliver's error messages).
inline bool is_one_line(const std::string& s) { return !s.empty() && s.find('\n') == s.size() - 1; }

}  // namespace sliver_test
