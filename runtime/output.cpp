#include "runtime/output.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "numerics/decimal.hpp"
#include "runtime/child_process.hpp"

namespace sliver::runtime {

namespace fs = std::filesystem;

std::string csv_text(const SimResult& r) {
  std::string out;
  const std::size_t w = r.columns.size();
  out.reserve(r.rows.size() * 12 + 256);
  for (std::size_t c = 0; c < w; ++c) {
    if (c) out += ',';
    out += r.columns[c];
  }
  out += '\n';
  for (std::size_t i = 0; i < r.row_count(); ++i) {
    for (std::size_t c = 0; c < w; ++c) {
      if (c) out += ',';
      const double v = r.rows[i * w + c];
      out += std::isnan(v) ? std::string("nan") : format_double(v);
    }
    out += '\n';
  }
  return out;
}

void write_csv(const std::string& path, const SimResult& result) { write_file_atomic(path, csv_text(result)); }

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json metrics_json(const Metrics& m) {
  nlohmann::json j;
  j["rms_tracking_error"] = number_or_null(m.rms_tracking_error);
  j["max_tracking_error"] = number_or_null(m.max_tracking_error);
  j["reaching_time"] = number_or_null(m.reaching_time);
  j["chattering_index"] = number_or_null(m.chattering_index);
  j["control_energy"] = number_or_null(m.control_energy);
  j["max_abs_input"] = number_or_null(m.max_abs_input);
  j["max_abs_command"] = number_or_null(m.max_abs_command);
  j["saturated_fraction"] = number_or_null(m.saturated_fraction);
  nlohmann::json est = nlohmann::json::array();
  for (const auto& e : m.estimation) {
    nlohmann::json x;
    x["estimator"] = e.monitor;
    x["rms"] = nlohmann::json::array();
    x["max_abs"] = nlohmann::json::array();
    for (double v : e.rms) x["rms"].push_back(number_or_null(v));
    for (double v : e.max_abs) x["max_abs"].push_back(number_or_null(v));
    est.push_back(x);
  }
  j["estimation_error"] = est;
  return j;
}

bool gnuplot_available() { return program_on_path("gnuplot"); }

namespace {

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else out += c;
  }
  return out + "'";
}

// A column name as a gnuplot `using` field; expressions in parentheses pass through.
std::string field(const std::string& s) { return (!s.empty() && s.front() == '(') ? s : quote(s); }

std::string script_for(const std::string&, const Figure& f, const std::string& tmp_png) {
  std::ostringstream g;
  g << "set terminal pngcairo size " << f.width << "," << f.height << " font 'Sans,9'\n";
  g << "set output " << quote(tmp_png) << "\n";
  g << "set datafile separator ','\nset grid\nset key top right opaque box\n";
  if (f.rows * f.cols > 1) g << "set multiplot layout " << f.rows << "," << f.cols << "\n";
  for (const auto& p : f.panels) {
    g << "set title " << quote(p.title) << "\nset xlabel " << quote(p.xlabel) << "\nset ylabel "
      << quote(p.ylabel) << "\n";
    g << (p.log_y ? "set logscale y\n" : "unset logscale y\n");
    if (p.x_range) g << "set xrange [" << format_double(p.x_range->first) << ":" << format_double(p.x_range->second) << "]\n";
    else g << "set autoscale x\n";
    if (p.y_range) g << "set yrange [" << format_double(p.y_range->first) << ":" << format_double(p.y_range->second) << "]\n";
    else g << "set autoscale y\n";
    g << "plot ";
    for (std::size_t i = 0; i < p.series.size(); ++i) {
      const auto& s = p.series[i];
      if (i) g << ", \\\n     ";
      g << quote(s.csv) << " using " << field(s.x) << ":" << field(s.y) << " with "
        << s.style << " title " << quote(s.title);
    }
    g << "\n";
  }
  if (f.rows * f.cols > 1) g << "unset multiplot\n";
  g << "set output\n";
  return g.str();
}

}  // namespace

std::vector<std::string> render_figures(const std::string& directory, const std::vector<Figure>& figures,
                                        std::vector<std::string>& warnings) {
  std::vector<std::string> written;
  if (figures.empty()) return written;
  if (!gnuplot_available()) {
    warnings.push_back("gnuplot not found: plots skipped");
    return written;
  }
  for (const auto& f : figures) {
    const fs::path png = fs::path(directory) / f.png;
    const fs::path tmp = fs::path(directory) / ("." + f.png + ".tmp." + std::to_string(::getpid()));
    // The kept script writes the final PNG; the one run writes a temporary file renamed afterwards.
    // Paths in the scripts are relative to the output directory, where gnuplot runs.
    write_file_atomic((fs::path(directory) / (f.png + ".gp")).string(), script_for(directory, f, f.png));
    const std::string run_name = "." + f.png + ".gp.tmp." + std::to_string(::getpid());
    const fs::path run_script = fs::path(directory) / run_name;
    write_file_atomic(run_script.string(), script_for(directory, f, tmp.filename().string()));
    const int status = run_program({"gnuplot", run_name}, directory);
    {
      std::error_code ec;
      fs::remove(run_script, ec);
    }
    if (status != 0 || !fs::exists(tmp)) {
      warnings.push_back("gnuplot failed on " + f.png + ".gp");
      std::error_code ec;
      fs::remove(tmp, ec);
      continue;
    }
    std::error_code ec;
    fs::rename(tmp, png, ec);
    if (ec) {
      warnings.push_back("cannot rename " + tmp.string());
      continue;
    }
    written.push_back(f.png);
  }
  return written;
}

}  // namespace sliver::runtime
