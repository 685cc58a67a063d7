// Shared pieces of the `sliver reproduce` experiments (one file per paper's experiment, listed in
// runtime/reproduce.cpp): the output context (directory, options, the report being filled), running a
// scenario with its files, figures, and the number formats of the tables.
// Table numbers: `fmt` prints 4 significant digits by default (tables are for reading; the exact values
// are in summary.json and the CSVs); `percent` one decimal.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "runtime/output.hpp"
#include "runtime/reproduce.hpp"
#include "runtime/scenario.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

// One experiment's output: every file written under `dir` is recorded with `file` (summary.json
// lists them), rows go into `report.rows`.
struct ReproduceContext {
  std::string dir;
  const ReproduceOptions& options;
  ReproduceReport& report;
  void note(const std::string& s) const;                 // progress line (silent without a callback)
  std::string path(const std::string& name) const;       // dir / name
  void file(const std::string& name) { report.files.push_back(name); }
};

namespace repro {

std::string fmt(double v, int digits = 4);  // "%.*g"; "n/a", "inf", "-inf" for non-finite values
std::string percent(double fraction);        // 0.123 -> "12.3 %"
nlohmann::json vec_json(const Eigen::VectorXd& v);

struct Run {
  Scenario scenario;
  SimResult result;
};

// Builds and runs one scenario (`prepare` may adjust it first); writes NAME.scenario.json and NAME.csv
// and records its metrics in report.runs[NAME] (a diverged run adds a warning).
Run run(ReproduceContext& ctx, const std::string& name, const nlohmann::json& scenario,
        const std::function<void(Scenario&)>& prepare = {});

// Renders the figures with gnuplot when plots are on (a missing gnuplot is a warning, not an error).
void figures(ReproduceContext& ctx, const std::vector<Figure>& figs);

PlotSeries line(const std::string& csv, const std::string& x, const std::string& y, const std::string& title);
PlotPanel panel(const std::string& title, const std::string& ylabel, std::vector<PlotSeries> series);  // x: t (s)
std::string col(const std::string& name);                          // gnuplot column('name')
std::string diff(const std::string& a, const std::string& b);      // (column a - column b)

}  // namespace repro
}  // namespace sliver::runtime
