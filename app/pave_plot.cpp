#include "app/pave_plot.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "app/output_files.hpp"
#include "numerics/decimal.hpp"

namespace sliver::app {
namespace {

struct ClassStyle {
  verify::PaveClass cls;
  const char* file;
  const char* colour;
  const char* title;
};

constexpr ClassStyle kStyles[] = {
    {verify::PaveClass::undecided, "pave_undecided.dat", "#bbbbbb", "undecided"},
    {verify::PaveClass::refuted, "pave_refuted.dat", "#d62728", "refuted"},
    {verify::PaveClass::certified, "pave_certified.dat", "#2ca02c", "certified"},
};

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

void plot_paving(const verify::PaveResult& result, const std::vector<std::string>& names,
                 const std::vector<std::size_t>& axes, const std::filesystem::path& directory) {
  const bool two_d = axes.size() == 2;
  std::vector<const ClassStyle*> present;
  for (const ClassStyle& style : kStyles) {
    std::ostringstream data;
    std::size_t rows = 0;
    for (const auto& b : result.boxes) {
      if (b.cls != style.cls) continue;
      const Interval& x = b.box[axes[0]];
      const Interval y = two_d ? b.box[axes[1]] : Interval(0.0, 1.0);
      data << format_double(x.lower()) << ' ' << format_double(x.upper()) << ' ' << format_double(y.lower())
           << ' ' << format_double(y.upper()) << '\n';
      ++rows;
    }
    write_file_atomically(directory / style.file, data.str());
    if (rows > 0) present.push_back(&style);
  }
  std::ostringstream script;
  script << "set xlabel " << quote(names[axes[0]]) << "\n";
  if (two_d) script << "set ylabel " << quote(names[axes[1]]) << "\n";
  else script << "unset ytics\nset yrange [0:1]\n";
  script << "set key outside right\nset style fill solid 0.85 border rgb '#333333'\n"
         << "set title 'sliver pave: guaranteed-stable set (certified)'\n";
  std::ostringstream plot;
  plot << "plot ";
  for (std::size_t i = 0; i < present.size(); ++i) {
    if (i) plot << ", ";
    plot << quote(present[i]->file) << " using (($1+$2)/2):(($3+$4)/2):1:2:3:4 with boxxyerror lc rgb '"
         << present[i]->colour << "' title '" << present[i]->title << "'";
  }
  plot << "\n";
  if (present.empty()) throw std::runtime_error("nothing to plot");
  script << "set terminal pngcairo size 900,700\nset output '.pave.png.tmp'\n" << plot.str()
         << "set terminal svg size 900,700\nset output '.pave.svg.tmp'\n" << plot.str() << "set output\n";
  write_file_atomically(directory / "pave.gp", script.str());
  const std::string command = "cd " + quote(directory.string()) + " && gnuplot pave.gp > /dev/null 2>&1";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("gnuplot failed on " + (directory / "pave.gp").string());
  std::filesystem::rename(directory / ".pave.png.tmp", directory / "pave.png");
  std::filesystem::rename(directory / ".pave.svg.tmp", directory / "pave.svg");
}

}  // namespace sliver::app
