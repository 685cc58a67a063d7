#include "runtime/certificate.hpp"

#include <cstdio>

#include "numerics/decimal.hpp"
#include "numerics/json_decimal.hpp"
#include "numerics/json_input.hpp"
#include "verify/certificate_json.hpp"
#include "verify/result_json.hpp"
#include "verify/spec_json.hpp"

namespace sliver::runtime {

Certificate certify_loop(const LoopProblem& loop, const CertificateOptions& o) {
  const verify::CompiledCondition condition = verify::compile_condition(loop.problem);
  verify::CertifyOptions options;
  options.min_width = loop.problem.min_width;
  options.max_boxes = o.max_boxes;
  options.threads = o.threads;
  options.quiet = true;
  verify::CertificateTree tree;
  if (!o.replay_file.empty() || o.replay) options.tree = &tree;
  Certificate c{loop, verify::certify_ito_condition(loop.problem, condition, options), o.max_boxes, {}, {}};
  if (!o.replay_file.empty()) write_replay_file(o.replay_file, loop, tree, c.result);
  if (o.replay) *o.replay = replay_certificate_json(loop, tree, c.result);
  if (loop.region) c.region = loop.region();
  if (loop.ismo_region) c.ismo_region = loop.ismo_region();
  return c;
}

bool Certificate::certified() const {
  // A Lyapunov certificate: the decrease proved and V proved positive definite. For a loop with a
  // region paving (ISMC) the claim is on the region R where the commanded torque is unsaturated, which
  // the three cases cover at every point (no point is undecided, ismc_region.hpp); the paving only
  // measures R, which must be shown non-empty.
  return result.status == verify::CertificateStatus::proved && result.lyapunov &&
         (!region || region->in_region_lower() > 0) && (!ismo_region || ismo_region->whole());
}

nlohmann::json certificate_json(const Certificate& c) {
  nlohmann::json j = nlohmann::json::parse(dump_json(verify::certify_result_json(c.loop.problem, c.result), -1));
  j["max_boxes"] = c.max_boxes;
  if (c.region)
    j["region"] = {{"switching", c.region->switching}, {"strip", c.region->strip},
                   {"near_zero", c.region->near_zero}, {"saturated", c.region->saturated},
                   {"undetermined", c.region->undetermined}, {"in_region_lower", c.region->in_region_lower()},
                   {"in_region_upper", c.region->in_region_upper()}, {"boxes", c.region->boxes}};
  if (c.ismo_region)
    j["region"] = {{"switching", c.ismo_region->switching}, {"strip", c.ismo_region->strip},
                   {"clipped", c.ismo_region->clipped}, {"undecided", c.ismo_region->undecided},
                   {"boxes", c.ismo_region->boxes}};
  return j;
}

std::string witness_text(const verify::ItoProblem& problem, const verify::CertifyResult& result) {
  std::string w;
  const auto names = problem.variable_names();
  for (std::size_t i = 0; i < names.size() && result.witness; ++i)
    w += (w.empty() ? "" : ", ") + names[i] + " = " + format_double(result.witness->point[i]);
  return w;
}

std::string verdict_text(const Certificate& c) {
  const verify::CertifyResult& r = c.result;
  switch (r.status) {
    case verify::CertificateStatus::proved:
      return "proved (" + std::string(r.lyapunov ? "Lyapunov certificate" : "decrease only: V not proved positive definite") +
             ", sup F = " + format_double(r.margin) + " < 0, " + std::to_string(r.boxes.proved) + " boxes)";
    case verify::CertificateStatus::vacuous:
      return "vacuous (the region is empty)";
    case verify::CertificateStatus::refuted:
      return "refuted (witness " + witness_text(c.loop.problem, r) + ")";
    case verify::CertificateStatus::unknown:
      break;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * r.volume_proved);
  return "unknown (" + std::string(buf) + " of the volume proved in " + std::to_string(c.max_boxes) + " boxes)";
}

std::string certificate_file_text(const LoopProblem& loop) {
  Json spec = verify::problem_to_json(loop.problem);
  Json out = Json::object();
  out["description"] = loop.covers;
  for (auto it = spec.begin(); it != spec.end(); ++it) out[it.key()] = it.value();
  return dump_json(out, 2) + "\n";
}

Json replay_certificate_json(const LoopProblem& loop, const verify::CertificateTree& tree,
                             const verify::CertifyResult& result) {
  verify::CertificateInfo info;
  info.command = "verify";
  info.claim = Json{{"status", verify::to_string(result.status)}};
  info.seconds = result.seconds;
  const Json spec = parse_json_keeping_decimals(certificate_file_text(loop));
  return verify::certificate_json(spec, loop.problem, tree, info);
}

void write_replay_file(const std::string& path, const LoopProblem& loop, const verify::CertificateTree& tree,
                       const verify::CertifyResult& result) {
  verify::write_file_atomically(path, dump_json(replay_certificate_json(loop, tree, result), 1) + "\n");
}

std::string replay_file_name(const std::string& problem_file) {
  const std::string ext = ".json";
  if (problem_file.size() > ext.size() && problem_file.compare(problem_file.size() - ext.size(), ext.size(), ext) == 0)
    return problem_file.substr(0, problem_file.size() - ext.size()) + ".cert.json";
  return problem_file + ".cert.json";
}

}  // namespace sliver::runtime
