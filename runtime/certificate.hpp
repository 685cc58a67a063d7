// Runs the verifier in process on a loop's problem (runtime/motor_certificates.hpp) and reports the
// verdict: the certificate file is the verify spec of the problem (verify/spec_json.hpp), so
// `sliver verify FILE` re-checks it with any budget. The result JSON is the verifier's
// (verify/result_json.hpp: status, lyapunov, boxes, volume fractions, witness) plus "max_boxes" and,
// for a loop with a region paving, "region" (volume fractions). Deterministic: the verifier's answer
// does not depend on the thread count.
#pragma once

#include <cstddef>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "numerics/json_input.hpp"
#include "runtime/motor_certificates.hpp"
#include "verify/branch_and_bound.hpp"
#include "verify/certificate_tree.hpp"

namespace sliver::runtime {

struct CertificateOptions {
  std::size_t max_boxes = 20000;  // verifier budget
  int threads = 0;                // 0: all cores
  // When not empty: the B&B records its box tree and certify_loop writes the replayable certificate
  // (verify/certificate_json.hpp, `sliver check FILE`) of the problem file's spec to this path,
  // atomically. Empty by default (no recording).
  std::string replay_file;
  // When set: the B&B records its box tree and certify_loop stores the replayable certificate here
  // instead (for a bundle of many certificates, verify/certificate_bundle.hpp). Null by default.
  Json* replay = nullptr;
};

struct Certificate {
  LoopProblem loop;
  verify::CertifyResult result;
  std::size_t max_boxes = 0;
  std::optional<IsmcRegion> region;  // the loop's region paving, when it has one
  std::optional<IsmoRegion> ismo_region;  // the ISMO's paving (every box must be covered)
  // Proved with V positive definite, and (with a region paving) a region R of positive volume.
  bool certified() const;
};

// Throws std::invalid_argument when the verifier rejects the problem.
Certificate certify_loop(const LoopProblem& loop, const CertificateOptions& options);

nlohmann::json certificate_json(const Certificate& certificate);
// "proved (margin M)", "refuted (witness x1 = .., ...)" or "unknown (P % of the volume proved, N boxes)".
std::string verdict_text(const Certificate& certificate);
// "x1 = v1, x2 = v2, ..." over the problem's variables (round-trip numbers); empty without a witness.
std::string witness_text(const verify::ItoProblem& problem, const verify::CertifyResult& result);

// The verify spec of the loop's problem, as the text of a JSON file.
std::string certificate_file_text(const LoopProblem& loop);

// Writes the replayable certificate of a run on loop.problem whose box tree is `tree` (the spec is the
// problem file's, certificate_file_text) to `path`, atomically. Throws std::runtime_error on I/O failure.
void write_replay_file(const std::string& path, const LoopProblem& loop, const verify::CertificateTree& tree,
                       const verify::CertifyResult& result);

// The replayable certificate itself (what write_replay_file writes).
Json replay_certificate_json(const LoopProblem& loop, const verify::CertificateTree& tree,
                             const verify::CertifyResult& result);

// The replayable certificate's name beside a problem file: "certificate_ismc.json" ->
// "certificate_ismc.cert.json" (".cert.json" appended to any other name).
std::string replay_file_name(const std::string& problem_file);

}  // namespace sliver::runtime
