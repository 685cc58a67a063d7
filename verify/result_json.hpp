// The verifier's result as JSON, one writer for every command that reports it (verify, pave,
// simulate, reproduce). Numbers go through json_from_double (shortest round trip, "inf"/"nan" as
// strings); print with dump_json (numerics/json_decimal.hpp).
//   {"status": "proved"|"refuted"|"unknown"|"vacuous", "lyapunov": bool, ["lyapunov_note": text],
//    "boxes": {"proved", "refuted", "undecided", "discarded"}, "volume_fraction": {"proved", "undecided"},
//    "margin": number|null, ["witness": {state/parameter names..., "value"}],
//    ["budget_exhausted": "boxes"|"memory"], "seconds": number}
// Exit codes of a verdict: 0 proved, 10 refuted, 20 unknown, 30 vacuous.
#pragma once

#include "numerics/json_input.hpp"
#include "verify/branch_and_bound.hpp"

namespace sliver::verify {

Json witness_json(const ItoProblem& problem, const Witness& witness);
Json certify_result_json(const ItoProblem& problem, const CertifyResult& result);
int certificate_exit_code(CertificateStatus status);

}  // namespace sliver::verify
