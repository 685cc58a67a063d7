// Pictures of a paving: a 2D projection (or a 1D strip) of the paved boxes, the three classes in
// distinct colours, axes labelled; PNG and SVG through gnuplot.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "verify/paver.hpp"

namespace sliver::app {

// Writes pave.png and pave.svg (and the gnuplot script and data next to them) into `directory`.
// axes: indices into the paved-variable list (one or two); names: the paved variables' names.
// Throws std::runtime_error if gnuplot fails.
void plot_paving(const verify::PaveResult& result, const std::vector<std::string>& names,
                 const std::vector<std::size_t>& axes, const std::filesystem::path& directory);

}  // namespace sliver::app
