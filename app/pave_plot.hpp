// Pictures of a paving: a 2D projection (or a 1D strip) of the paved boxes, the three classes in
// distinct colours, axes labelled; PNG and SVG through gnuplot.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "verify/paver.hpp"

namespace sliver::app {

// Writes pave.png and pave.svg (and the gnuplot script and data next to them) into `directory` (the
// staging directory of the command's output set: pictures appear only with the rest of the set).
// axes: indices into the paved-variable list (one or two); names: the paved variables' names.
// Throws std::runtime_error if gnuplot fails, Interrupted after SIGINT/SIGTERM.
void plot_paving(const verify::PaveResult& result, const std::vector<std::string>& names,
                 const std::vector<std::size_t>& axes, const std::filesystem::path& directory);

}  // namespace sliver::app
