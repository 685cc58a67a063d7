// `sliver reproduce NAME|all --out DIR [--json] [--quiet]`: runs the experiments of papers 000 and 004
// (ismc-motor, ismo-motor, ito-scalar, adaptive-tutorial, adaptive-pneumatic), prints the table
// "quantity | paper | sliver | note" (or JSON with --json), and writes CSV, plots and summary.json
// into DIR (DIR/NAME/ for `all`). Exit codes: 0 ok, 2 unknown NAME, 1 output could not be written.
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/subcommands.hpp"
#include "runtime/output.hpp"
#include "runtime/output_set.hpp"
#include "runtime/reproduce.hpp"
#include "runtime/scenario.hpp"

namespace sliver::app {

nlohmann::json certify_spec_file(const std::string& path, std::size_t max_boxes);  // simulate_command.cpp

namespace {

constexpr std::size_t kReproduceCertifyBoxes = 20000;

// ismc-motor writes the verify specs of its two closed loops: run the verifier on them (a bounded
// budget) and add the verdicts to the table and to summary.json.
void add_certification(runtime::ReproduceReport& report, const std::string& dir) {
  if (report.experiment != "ismc-motor") return;
  std::string verdicts;
  for (const char* loop : {"state_feedback", "ismc"}) {
    const std::string file = std::string("certify_spec_") + loop + ".json";
    std::string status;
    try {
      const nlohmann::json cert = certify_spec_file((std::filesystem::path(dir) / file).string(), kReproduceCertifyBoxes);
      report.extra["certification_" + std::string(loop)] = cert;
      status = cert["status"].get<std::string>();
      if (status == "proved" && cert.value("lyapunov", false) != true)
        status += " (decrease only: V not proved positive definite)";
      if (cert.contains("witness")) {
        std::string w;
        for (const auto& [k, v] : cert["witness"].items())
          if (k != "value") w += (w.empty() ? "" : ", ") + k + " = " + runtime::number_or_null(v.get<double>()).dump();
        status += " (witness " + w + ")";
      }
    } catch (const std::exception& e) {
      status = std::string("verifier error: ") + e.what();
    }
    verdicts += (verdicts.empty() ? "" : " / ") + status;
  }
  report.rows.push_back({"sliver verify on the specs (≤ 20000 boxes): state feedback / ISMC",
                         "— (the slides prove the design condition by construction)", verdicts,
                         "refuted: a point where L V ≥ −qᵀ|x| (this P does not prove the loop there); unknown: budget spent"});
  runtime::write_file_atomic((std::filesystem::path(dir) / "summary.json").string(),
                             runtime::report_json(report).dump(2) + "\n");
}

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
      add_certification(report, dir);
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
                  "ismc-motor, ismo-motor, ito-scalar, adaptive-tutorial, adaptive-pneumatic or all")
      ->required();
  cmd->add_option("--out", options->out, "Output directory")->required();
  cmd->add_flag("--json", options->json, "Print the summary JSON instead of the table");
  cmd->add_flag("--quiet", options->quiet, "No progress on stderr");
  cmd->callback([&action, options] { action = [options] { return run_reproduce(*options); }; });
}

}  // namespace sliver::app
