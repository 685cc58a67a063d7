// replay_matrix_certificate: the independent checker of matrix-equation certificates (`sliver synth
// lyap|care|dnn-riccati --certificate FILE` and the DNN reproductions; format "sliver-matrix-certificate"
// version 1, specified in docs/synthesis.md). It shares no code with synthesis/: from the data as
// written (each decimal re-enclosed in MPFI and checked to lie inside its recorded enclosure) it builds
// the equation At^T P + P At + P S P + Q = 0 itself (for the DNN observer data also R_j and Q_j, with
// interval inverses and lambda_max bounds of its own), then confirms each claim in MPFI:
//   symmetric_solution  a Krawczyk test (check/riccati_krawczyk) of the claimed symmetric enclosure;
//   positive_definite   interval Cholesky of the enclosure ("refuted": a vector v with v^T P v <= 0);
//   stabilizing         At + S P Hurwitz for every P in the enclosure (Lyapunov inequality);
//   a_hurwitz           At Hurwitz (DNN: A_j);   hypotheses (DNN observer data): Theorem 1's.
// Claims marked "unknown" are not asserted and not checked.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <stdexcept>
#include <string>

#include "numerics/json_input.hpp"

namespace sliver::check {

inline constexpr const char* kMatrixCertificateFormat = "sliver-matrix-certificate";

class MalformedMatrixCertificate : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct MatrixReplayReport {
  bool confirmed = false;
  std::string failure;   // the first claim (or input) that failed, with the reason
  std::string kind;      // "lyap", "care", "dnn-riccati"
  std::size_t equations = 0;
  std::size_t claims_confirmed = 0;
  double seconds = 0;         // CPU time of the replay (std::clock)
  double proof_seconds = -1;  // as recorded: the solver's CPU time (-1: not recorded)
};

bool is_matrix_certificate(const Json& document);

// Throws MalformedMatrixCertificate for input that is not a certificate of this format and version.
MatrixReplayReport replay_matrix_certificate(const Json& certificate);

// `sliver check` for this kind: prints the verdict to out (errors to err) and returns the exit code:
// 0 every claim confirmed, 1 a claim rejected (named), 2 malformed.
int check_matrix_certificate(const std::string& file, const Json& certificate, std::ostream& out, std::ostream& err);

}  // namespace sliver::check
