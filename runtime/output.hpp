// Output files of `sliver simulate` and `sliver reproduce`: every file is written atomically
// (runtime/output_set.hpp), CSV with a header row and shortest round-trip numbers, summary JSON, and
// PNG plots through gnuplot run without a shell (pngcairo terminal; when gnuplot is missing the plots
// are skipped with a warning, the run itself still succeeds).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "runtime/output_set.hpp"
#include "runtime/simulator.hpp"

namespace sliver::runtime {

std::string csv_text(const SimResult& result);
void write_csv(const std::string& path, const SimResult& result);

// Metrics as JSON (NaN → null).
nlohmann::json metrics_json(const Metrics& metrics);
// A double as JSON (NaN or ±inf → null).
nlohmann::json number_or_null(double v);

struct PlotSeries {
  std::string csv;      // CSV file name (in the output directory)
  std::string x, y;     // column names, or gnuplot expressions in parentheses, e.g. "(abs($5))"
  std::string title;
  std::string style = "lines";
};

struct PlotPanel {
  std::string title, xlabel, ylabel;
  std::vector<PlotSeries> series;
  bool log_y = false;
  std::optional<std::pair<double, double>> x_range = std::nullopt, y_range = std::nullopt;
};

struct Figure {
  std::string png;  // file name in the output directory
  std::vector<PlotPanel> panels;
  int rows = 1, cols = 1;
  int width = 900, height = 600;
};

// Renders the figures with gnuplot into `directory` (each script is kept as <png>.gp next to it).
// Returns the PNG files written; warnings (gnuplot missing or failing) go to `warnings`.
std::vector<std::string> render_figures(const std::string& directory, const std::vector<Figure>& figures,
                                        std::vector<std::string>& warnings);

bool gnuplot_available();

}  // namespace sliver::runtime
