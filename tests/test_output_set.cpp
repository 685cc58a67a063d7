// runtime/output_set and runtime/child_process: an output set appears whole or not at all, other
// files of the directory stay; helper programs run with argv as given, in a working directory.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "numerics/interrupt.hpp"
#include "runtime/child_process.hpp"
#include "runtime/output_set.hpp"
#include "cli_run.hpp"

using namespace sliver;
namespace fs = std::filesystem;

namespace {

fs::path fresh_directory(const std::string& name) {
  const fs::path d = sliver_test::cli_scratch_dir() / ("output_set_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t entries(const fs::path& d) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

}  // namespace

TEST_CASE("an output set replaces the old set at commit and only then") {
  const fs::path dir = fresh_directory("commit");
  runtime::write_file_atomic(dir / "a.json", "old a");
  runtime::write_file_atomic(dir / "notes.txt", "the user's own file");
  {
    runtime::OutputSet set(dir);
    set.write("a.json", "new a");
    set.write("b.png", "new b");
    CHECK(read(dir / "a.json") == "old a");  // nothing visible before commit
    CHECK_FALSE(fs::exists(dir / "b.png"));
    set.commit();
  }
  CHECK(read(dir / "a.json") == "new a");
  CHECK(read(dir / "b.png") == "new b");
  CHECK(read(dir / "notes.txt") == "the user's own file");
  CHECK(entries(dir) == 3);  // no staging directory left
}

TEST_CASE("an abandoned or interrupted output set leaves the old set and no staging directory") {
  const fs::path dir = fresh_directory("abandon");
  runtime::write_file_atomic(dir / "a.json", "old a");
  {
    runtime::OutputSet set(dir);
    set.write("a.json", "new a");
  }
  CHECK(read(dir / "a.json") == "old a");
  CHECK(entries(dir) == 1);
  {
    runtime::OutputSet set(dir);
    set.write("a.json", "new a");
    set_interrupt_signal(15);
    CHECK_THROWS_AS(set.commit(), Interrupted);
    set_interrupt_signal(0);
  }
  CHECK(read(dir / "a.json") == "old a");
  CHECK(entries(dir) == 1);
}

TEST_CASE("helper programs get their argv unquoted, in the given directory") {
  const fs::path dir = fresh_directory("it's");
  CHECK(runtime::program_on_path("sh"));
  CHECK_FALSE(runtime::program_on_path("no-such-program-sliver"));
  CHECK(runtime::run_program({"touch", "it's; rm -rf x"}, dir) == 0);
  CHECK(fs::exists(dir / "it's; rm -rf x"));
  CHECK(runtime::run_program({"sh", "-c", "exit 3"}, dir) == 3);
  CHECK(runtime::run_program({"no-such-program-sliver"}, dir) == -1);
  // An interrupt while the child runs terminates it and throws.
  set_interrupt_signal(2);
  CHECK_THROWS_AS(runtime::run_program({"sleep", "30"}, dir), Interrupted);
  set_interrupt_signal(0);
}
