// Writing result files without ever leaving a half-written or corrupted file behind: content goes to
// a temporary file in the same directory, which is then renamed over the target (atomic on POSIX).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace sliver::app {

// Creates `directory` (and parents) if needed; throws std::runtime_error with the reason on failure.
void ensure_directory(const std::filesystem::path& directory);
// Writes `content` to `path` atomically; throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace sliver::app
