#include "verify/memory_budget.hpp"

#include <unistd.h>

#include <cctype>
#include <limits>
#include <stdexcept>

#include "numerics/interval.hpp"
#include "verify/branch_and_bound.hpp"

namespace sliver::verify {

std::size_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;
  const auto p = static_cast<std::size_t>(pages), s = static_cast<std::size_t>(page);
  return p > std::numeric_limits<std::size_t>::max() / s ? std::numeric_limits<std::size_t>::max() : p * s;
}

std::size_t default_memory_budget() {
  const std::size_t physical = physical_memory_bytes();
  return physical == 0 ? std::size_t{1} << 30 : physical / 2;
}

std::size_t parse_memory_size(const std::string& text) {
  auto bad = [&] { return std::invalid_argument("--max-memory: '" + text + "' is not a size in bytes (e.g. 512M, 4G)"); };
  std::size_t i = 0;
  std::size_t value = 0;
  const std::size_t max = std::numeric_limits<std::size_t>::max();
  while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
    const std::size_t digit = static_cast<std::size_t>(text[i] - '0');
    if (value > (max - digit) / 10) throw bad();
    value = value * 10 + digit;
    ++i;
  }
  if (i == 0) throw bad();
  std::string suffix;
  for (; i < text.size(); ++i) suffix += static_cast<char>(std::toupper(static_cast<unsigned char>(text[i])));
  int shift = 0;
  if (suffix.empty() || suffix == "B") shift = 0;
  else if (suffix == "K" || suffix == "KB" || suffix == "KIB") shift = 10;
  else if (suffix == "M" || suffix == "MB" || suffix == "MIB") shift = 20;
  else if (suffix == "G" || suffix == "GB" || suffix == "GIB") shift = 30;
  else if (suffix == "T" || suffix == "TB" || suffix == "TIB") shift = 40;
  else throw bad();
  if (value == 0 || value > (max >> shift)) throw bad();
  return value << shift;
}

std::size_t bytes_per_box(std::size_t num_variables) {
  // The vector header, its heap block (with the allocator's header, rounded up), the outcome slot.
  const std::size_t sides = num_variables * sizeof(Interval);
  const std::size_t heap = (sides + 16 + 15) / 16 * 16;
  return sizeof(Box) + heap + sizeof(BoxOutcome);
}

}  // namespace sliver::verify
