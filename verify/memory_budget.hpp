// Memory budget of the box searches (verifier, paver): an estimate of the bytes a pending box costs,
// checked as the queue grows, so a search that would exhaust memory stops with an honest "unknown"
// (budget exhausted) instead of std::bad_alloc. Sizes in bytes.
#pragma once

#include <cstddef>
#include <string>

namespace sliver::verify {

// Physical memory of the machine (0 when the system does not say).
std::size_t physical_memory_bytes();
// Half the physical memory (1 GiB when it is unknown): the default of --max-memory.
std::size_t default_memory_budget();
// "1000", "512K", "64M", "2G" (powers of 1024; also "KiB", "MB"-style suffixes, case-insensitive).
// Throws std::invalid_argument naming the text on anything else, zero, or overflow.
std::size_t parse_memory_size(const std::string& text);
// Estimated bytes held per queued box of `num_variables` sides: the box itself with its allocation
// and the per-box outcome the wave keeps, in the current wave and the next one.
std::size_t bytes_per_box(std::size_t num_variables);

}  // namespace sliver::verify
