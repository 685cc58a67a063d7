#include "runtime/certificate.hpp"

#include <cstdio>

#include "numerics/decimal.hpp"
#include "numerics/json_decimal.hpp"
#include "verify/spec_json.hpp"

namespace sliver::runtime {

Certificate certify_loop(const LoopProblem& loop, const CertificateOptions& o) {
  const verify::CompiledCondition condition = verify::compile_condition(loop.problem);
  verify::CertifyOptions options;
  options.min_width = loop.problem.min_width;
  options.max_boxes = o.max_boxes;
  options.threads = o.threads;
  options.quiet = true;
  Certificate c{loop, verify::certify_ito_condition(loop.problem, condition, options), o.max_boxes, {}};
  if (loop.region) c.region = loop.region();
  return c;
}

bool Certificate::certified() const {
  return result.status == verify::CertificateStatus::proved && (!region || region->certified() > 0);
}

nlohmann::json certificate_json(const Certificate& c) {
  const verify::CertifyResult& r = c.result;
  nlohmann::json j;
  j["status"] = verify::to_string(r.status);
  j["max_boxes"] = c.max_boxes;
  j["boxes"] = {{"proved", r.boxes.proved}, {"refuted", r.boxes.refuted}, {"undecided", r.boxes.undecided},
                {"discarded", r.boxes.discarded}};
  j["volume_fraction"] = {{"proved", r.volume_proved}, {"undecided", r.volume_undecided}};
  if (r.boxes.proved > 0) j["margin"] = r.margin;
  if (c.region)
    j["region"] = {{"switching", c.region->switching}, {"strip", c.region->strip},
                   {"near_zero", c.region->near_zero}, {"saturated", c.region->saturated},
                   {"undecided", c.region->undecided}, {"boxes", c.region->boxes}};
  if (r.witness) {
    nlohmann::json w;
    const auto names = c.loop.problem.variable_names();
    for (std::size_t i = 0; i < names.size(); ++i) w[names[i]] = r.witness->point[i];
    w["value"] = r.witness->value_lower;
    j["witness"] = w;
  }
  return j;
}

std::string verdict_text(const Certificate& c) {
  const verify::CertifyResult& r = c.result;
  switch (r.status) {
    case verify::CertificateStatus::proved:
      return "proved (sup F = " + format_double(r.margin) + " < 0, " + std::to_string(r.boxes.proved) + " boxes)";
    case verify::CertificateStatus::refuted: {
      std::string w;
      const auto names = c.loop.problem.variable_names();
      for (std::size_t i = 0; i < names.size() && r.witness; ++i)
        w += (w.empty() ? "" : ", ") + names[i] + " = " + format_double(r.witness->point[i]);
      return "refuted (witness " + w + ")";
    }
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

}  // namespace sliver::runtime
