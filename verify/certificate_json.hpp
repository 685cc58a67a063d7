// The certificate file of `sliver verify --certificate` and `sliver pave --certificate`: the problem as
// proved (every decimal input as written, with the double interval that the proof used for it), the
// recorded box tree (zlib-compressed, base64), the witnesses and the claim. Format: docs/verify.md
// ("Replayable certificates"); `sliver check` (check/) replays it.
#pragma once

#include <string>
#include <vector>

#include "numerics/json_input.hpp"
#include "verify/certificate_tree.hpp"
#include "verify/ito_problem.hpp"

namespace sliver::verify {

constexpr int kCertificateVersion = 1;

struct CertificateInfo {
  std::string command;              // "verify" or "pave"
  std::vector<std::string> paved;   // pave: the paved parameters, in --over order
  Json claim;                       // what the run concluded (status, counts)
  double seconds = 0;               // proof time, for the record
};

// `spec` is the spec as read (numbers kept as decimal text); `problem` was read from it.
// Throws std::invalid_argument if the spec lacks a field the problem has.
Json certificate_json(const Json& spec, const ItoProblem& problem, const CertificateTree& tree,
                      const CertificateInfo& info);

// Writes `text` to `path` atomically (a temporary file in the same folder, renamed over `path`).
// Throws std::runtime_error naming the file.
void write_file_atomically(const std::string& path, const std::string& text);

// Base64 of the zlib-compressed bytes (and back, for tests). Throws std::invalid_argument on bad data.
std::string pack_bytes(const std::vector<std::uint8_t>& bytes);
std::vector<std::uint8_t> unpack_bytes(const std::string& text);

}  // namespace sliver::verify
