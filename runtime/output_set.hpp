// Writing result files so that a reader never sees a half-written file or a mix of two runs.
//
// write_file_atomic: content goes to a temporary file in the same directory, renamed over the target
// (atomic on POSIX). OutputSet: a command's whole set of files (JSON, CSV, data, pictures) is written
// into a staging directory inside the target directory, then commit() renames every staged file into
// place with SIGINT/SIGTERM blocked, so an interrupted run leaves the previous set untouched and a
// finished one leaves the complete new set (a SIGKILL during the few renames of commit() is the one
// case that can mix them). An OutputSet destroyed without commit() removes its staging directory.
// Files of the target directory that the new set does not contain are left alone.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace sliver::runtime {

// Creates `directory` (and parents) if needed; throws std::runtime_error with the reason on failure.
void ensure_directory(const std::filesystem::path& directory);
// Writes `content` to `path` atomically; throws std::runtime_error naming the path on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

class OutputSet {
 public:
  // Creates `directory` if needed and a fresh staging directory inside it.
  explicit OutputSet(std::filesystem::path directory);
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  const std::filesystem::path& directory() const { return directory_; }
  // Where the files of the set are written before commit() (tools such as gnuplot may write there).
  const std::filesystem::path& staging() const { return staging_; }
  // The staged path of file `name`.
  std::filesystem::path path(const std::string& name) const { return staging_ / name; }
  void write(const std::string& name, std::string_view content);
  // Moves every staged file into directory(); throws std::runtime_error when a rename fails.
  void commit();

 private:
  std::filesystem::path directory_, staging_;
  bool committed_ = false;
};

}  // namespace sliver::runtime
