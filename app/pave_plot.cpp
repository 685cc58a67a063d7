#include "app/pave_plot.hpp"

#include <sstream>
#include <stdexcept>

#include "runtime/child_process.hpp"
#include "runtime/output_set.hpp"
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
    {verify::PaveClass::vacuous, "pave_vacuous.dat", "#ffffff", "vacuous (empty region)"},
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
    runtime::write_file_atomic(directory / style.file, data.str());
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
  script << "set terminal pngcairo size 900,700\nset output 'pave.png'\n" << plot.str()
         << "set terminal svg size 900,700\nset output 'pave.svg'\n" << plot.str() << "set output\n";
  runtime::write_file_atomic(directory / "pave.gp", script.str());
  // No shell: the directory's name needs no quoting; gnuplot runs in it and reads relative names.
  if (runtime::run_program({"gnuplot", "pave.gp"}, directory) != 0)
    throw std::runtime_error("gnuplot failed on pave.gp");
}

}  // namespace sliver::app
