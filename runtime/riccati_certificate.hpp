// Writes the replayable certificate of a matrix-equation claim (format "sliver-matrix-certificate",
// version 1, docs/synthesis.md): the equation's data as given (each number as written with its
// enclosure, or the exact double bounds of an interval), the verified enclosure of each solution and
// the claims the solver proved. `sliver check FILE` replays it with the independent checker
// (check/riccati_replay), which shares no code with the solvers.
#pragma once

#include <string>
#include <vector>

#include "numerics/eigen_interval.hpp"
#include "numerics/json_input.hpp"
#include "synthesis/certainty.hpp"
#include "synthesis/dnn_observer.hpp"

namespace sliver {

// A spec's matrix (rows, or a bare number: 1 x 1, or s I of size identity_size when that is > 0),
// from a document parsed with parse_json_keeping_decimals: entries [text, lo, hi]. Throws
// std::invalid_argument naming `what` for a non-number.
Json certificate_data(const Json& given, const std::string& what, Eigen::Index identity_size = 0);
// An interval matrix (data that are doubles or intervals): entries [lo, hi].
Json certificate_data(const IntervalMatrix& m);
// The observer data of the DNN Riccati conditions, every field as its interval matrix (scalars 1 x 1).
Json certificate_data(const DnnObserverData& d);

struct MatrixCertificateEquation {
  std::string name;           // "P", "X", "riccati_1", ...
  IntervalMatrix enclosure;   // verified enclosure of the symmetric solution
  Certainty positive_definite = Certainty::unknown;
  Certainty stabilizing = Certainty::unknown;  // care and dnn-riccati
  Certainty a_hurwitz = Certainty::unknown;    // dnn-riccati
};

// kind "lyap" (form "AtP+PA" | "AP+PAt"), "care" ("lqr" | "lqe"), "dnn-riccati" ("direct" |
// "observer"; the observer form also records the Theorem 1 hypotheses as proved). proof_seconds < 0:
// not recorded.
Json matrix_certificate(const std::string& kind, const std::string& form, Json data,
                        const std::vector<MatrixCertificateEquation>& equations, double proof_seconds);

// Atomic write (a temporary file renamed over `path`); throws std::runtime_error on I/O failure.
void write_matrix_certificate(const std::string& path, const Json& certificate);

}  // namespace sliver
