#include "app/pave_request.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sliver::app {

verify::PaveOptions pave_options_for(const verify::ItoProblem& problem, const std::vector<std::string>& over,
                                     double min_width, double state_min_width) {
  verify::PaveOptions options;
  if (over.empty()) throw std::invalid_argument("--over needs at least one parameter");
  const auto names = problem.variable_names();
  double widest = 0;
  for (const auto& name : over) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::invalid_argument("--over: unknown variable '" + name + "'");
    const std::size_t index = static_cast<std::size_t>(it - names.begin());
    if (index < problem.states.size()) throw std::invalid_argument("--over: '" + name + "' is a state, not a parameter");
    if (std::find(options.paved.begin(), options.paved.end(), index) != options.paved.end())
      throw std::invalid_argument("--over: '" + name + "' given twice");
    options.paved.push_back(index);
    const Interval& range = problem.params[index - problem.states.size()].outer;
    if (!(std::nextafter(range.lower(), kInf) < range.upper()))
      throw std::invalid_argument("--over: the range of '" + name + "' has no double strictly inside, so it cannot be split");
    widest = std::max(widest, width(range));
  }
  options.tolerance = min_width > 0 ? min_width : widest / 100;
  options.min_width = state_min_width > 0 ? state_min_width : problem.min_width;
  return options;
}

}  // namespace sliver::app
