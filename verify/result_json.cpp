#include "verify/result_json.hpp"

#include "numerics/json_decimal.hpp"

namespace sliver::verify {

Json witness_json(const ItoProblem& problem, const Witness& witness) {
  Json w = Json::object();
  const auto names = problem.variable_names();
  for (std::size_t i = 0; i < names.size() && i < witness.point.size(); ++i)
    w[names[i]] = json_from_double(witness.point[i]);
  w["value"] = json_from_double(witness.value_lower);
  return w;
}

Json certify_result_json(const ItoProblem& problem, const CertifyResult& r) {
  Json out = Json::object();
  out["status"] = to_string(r.status);
  out["lyapunov"] = r.lyapunov;
  if (!r.lyapunov_note.empty()) out["lyapunov_note"] = r.lyapunov_note;
  out["boxes"] = Json{{"proved", r.boxes.proved}, {"refuted", r.boxes.refuted},
                      {"undecided", r.boxes.undecided}, {"discarded", r.boxes.discarded}};
  out["volume_fraction"] = Json{{"proved", json_from_double(r.volume_proved)},
                                {"undecided", json_from_double(r.volume_undecided)}};
  out["margin"] = r.boxes.proved > 0 ? json_from_double(r.margin) : Json(nullptr);
  if (r.witness) out["witness"] = witness_json(problem, *r.witness);
  if (!r.budget_exhausted.empty()) out["budget_exhausted"] = r.budget_exhausted;
  out["seconds"] = json_from_double(r.seconds);
  return out;
}

int certificate_exit_code(CertificateStatus status) {
  switch (status) {
    case CertificateStatus::proved: return 0;
    case CertificateStatus::refuted: return 10;
    case CertificateStatus::unknown: return 20;
    case CertificateStatus::vacuous: return 30;
  }
  return 20;
}

}  // namespace sliver::verify
