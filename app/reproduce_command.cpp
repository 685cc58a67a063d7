// `sliver reproduce NAME|all --out DIR [--json] [--quiet]`: runs the experiments of papers 000 and 004
// (ismc-motor, ismo-motor, ito-scalar, adaptive-tutorial, adaptive-pneumatic, dnn-furuta, dnn-ozonation), prints the table
// "quantity | paper | sliver | note" (or JSON with --json), and writes CSV, plots and summary.json
// into DIR (DIR/NAME/ for `all`). Exit codes: 0 ok, 2 unknown NAME, 1 output could not be written.
#include <iostream>
#include <memory>

#include "app/subcommands.hpp"
#include "runtime/output_set.hpp"
#include "runtime/reproduce.hpp"
#include "runtime/scenario.hpp"

namespace sliver::app {

namespace {

struct ReproduceCliOptions {
  std::string name, out;
  bool json = false, quiet = false;
};

int run_reproduce(const ReproduceCliOptions& o) {
  std::vector<std::string> names;
  if (o.name == "all") {
    names = runtime::reproduce_names();
  } else if (runtime::is_reproduce_name(o.name)) {
    names = {o.name};
  } else {
    std::string known;
    for (const auto& n : runtime::reproduce_names()) known += (known.empty() ? "" : ", ") + n;
    std::cerr << "sliver reproduce: unknown experiment \"" << o.name << "\" (" << known << ", all)\n";
    return kExitBadInput;
  }
  runtime::ReproduceOptions options;
  if (!o.quiet) options.progress = [](const std::string& s) { std::cerr << "sliver reproduce: " << s << "\n"; };
  nlohmann::json all = nlohmann::json::array();
  try {
    for (const auto& name : names) {
      // Staged: an interrupted run never leaves new files beside old ones.
      runtime::OutputSet set(names.size() > 1 ? o.out + "/" + name : o.out);
      const std::string dir = set.staging().string();
      auto report = runtime::reproduce(name, dir, options);
      set.commit();
      if (!o.quiet)
        for (const auto& w : report.warnings) std::cerr << "sliver reproduce: warning: " << w << "\n";
      if (o.json)
        all.push_back(runtime::report_json(report));
      else
        std::cout << runtime::format_table(report) << "\n" << std::flush;
    }
  } catch (const runtime::ScenarioError& e) {
    std::cerr << "sliver reproduce: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "sliver reproduce: " << e.what() << "\n";
    return 1;
  }
  if (o.json) std::cout << (names.size() == 1 ? all[0] : all).dump(2) << "\n";
  return kExitOk;
}

}  // namespace

void add_reproduce_command(CLI::App& cli, Action& action) {
  auto options = std::make_shared<ReproduceCliOptions>();
  CLI::App* cmd = cli.add_subcommand("reproduce", "Reproduce a paper experiment and compare with the paper");
  cmd->add_option("name", options->name,
                  "ismc-motor, ismo-motor, ito-scalar, adaptive-tutorial, adaptive-pneumatic, dnn-furuta, dnn-ozonation or all")
      ->required();
  cmd->add_option("--out", options->out, "Output directory")->required();
  cmd->add_flag("--json", options->json, "Print the summary JSON instead of the table");
  cmd->add_flag("--quiet", options->quiet, "No progress on stderr");
  cmd->callback([&action, options] { action = [options] { return run_reproduce(*options); }; });
}

}  // namespace sliver::app
