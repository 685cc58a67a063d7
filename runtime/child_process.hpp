// Running a helper program (gnuplot) without a shell: argv is passed as is (no quoting, so names
// such as "it's" are safe), in a given working directory, stdout and stderr discarded. While it
// runs the interrupt flag is polled: after SIGINT/SIGTERM the child is terminated and Interrupted
// is thrown (numerics/interrupt.hpp), so a Ctrl-C during plotting stops sliver too.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sliver::runtime {

// Is `program` an executable file in one of the PATH directories?
bool program_on_path(const std::string& program);
// Exit status of the program (0 success), or -1 when it could not be started or died of a signal.
int run_program(const std::vector<std::string>& argv, const std::filesystem::path& working_directory);

}  // namespace sliver::runtime
