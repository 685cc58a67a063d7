#include "runtime/output_set.hpp"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "numerics/interrupt.hpp"

namespace sliver::runtime {

namespace fs = std::filesystem;

void ensure_directory(const fs::path& directory) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw std::runtime_error("cannot create directory " + directory.string() + ": " + ec.message());
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const fs::path tmp = dir / ("." + path.filename().string() + ".tmp." + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot write " + path.string() + ": " + ec.message());
  }
}

OutputSet::OutputSet(fs::path directory) : directory_(std::move(directory)) {
  ensure_directory(directory_);
  staging_ = directory_ / (".sliver-staging." + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(staging_, ec);  // left over by an earlier process with the same id
  ensure_directory(staging_);
}

OutputSet::~OutputSet() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

void OutputSet::write(const std::string& name, std::string_view content) { write_file_atomic(staging_ / name, content); }

void OutputSet::commit() {
  throw_if_interrupted();  // an interrupted run keeps the previous set
  std::vector<fs::path> staged;
  for (const auto& entry : fs::directory_iterator(staging_))
    if (entry.is_regular_file()) staged.push_back(entry.path());
  {
    SignalBlock block;
    for (const fs::path& p : staged) {
      std::error_code ec;
      fs::rename(p, directory_ / p.filename(), ec);
      if (ec) throw std::runtime_error("cannot move " + p.filename().string() + " into " + directory_.string() + ": " + ec.message());
    }
    committed_ = true;
  }
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

}  // namespace sliver::runtime
