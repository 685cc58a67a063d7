// `sliver reproduce NAME|all`: the experiments of the papers, each run from documented
// scenarios (written next to the results), with a table "quantity | paper | sliver | note", CSV
// trajectories, PNG plots that mirror the papers' figures, and summary.json
// ({"experiment", "rows": [{"quantity", "paper", "sliver", "note"}], "runs", "files", ...}).
// For each loop with a certificate the verifier runs in process: the row's quantity starts with
// "certificate:" and its sliver value with "proved", "refuted" or "unknown"; the certificate file
// (a verify spec) is written next to the results.
// Names: ismc-motor, ismo-motor, ito-scalar, adaptive-tutorial, adaptive-pneumatic,
// boundary-layer-cart, ftsmc-pendulum, hosm-differentiator, hosm-controllers, dnn-furuta, dnn-ozonation.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sliver::runtime {

struct ReproduceRow {
  std::string quantity, paper, sliver, note;
};

struct ReproduceReport {
  std::string experiment;
  std::vector<ReproduceRow> rows;
  nlohmann::json runs = nlohmann::json::object();  // metrics per run
  nlohmann::json extra = nlohmann::json::object();
  std::vector<std::string> files;
  std::vector<std::string> warnings;
};

struct ReproduceOptions {
  std::function<void(const std::string&)> progress;  // null: silent
  bool plots = true;
  std::size_t certify_boxes = 200000;  // verifier budget per loop certificate
};

const std::vector<std::string>& reproduce_names();
bool is_reproduce_name(const std::string& name);

// Runs one experiment into `directory` (created), writes its files and summary.json.
ReproduceReport reproduce(const std::string& name, const std::string& directory, const ReproduceOptions& options);

// "quantity | paper | sliver | note" as a Markdown table.
std::string format_table(const ReproduceReport& report);
// The scenario of the ISMC loop that `reproduce ismc-motor` simulates and certifies.
nlohmann::json ismc_motor_scenario();
nlohmann::json report_json(const ReproduceReport& report);

}  // namespace sliver::runtime
