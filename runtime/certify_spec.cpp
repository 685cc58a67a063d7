#include "runtime/certify_spec.hpp"

#include <cmath>
#include <numbers>


namespace sliver::runtime {
namespace {

using nlohmann::json;

json matrix_json(const Eigen::Matrix2d& P) {
  return json::array({json::array({P(0, 0), P(0, 1)}), json::array({P(1, 0), P(1, 1)})});
}

json box(double lo, double hi) { return json::array({lo, hi}); }

}  // namespace

json state_feedback_spec(const MotorDesign& d, const Eigen::Vector2d& k, const Eigen::Matrix2d& P,
                         const Eigen::Vector2d& q, double process_noise, const MotorSpecOptions& o) {
  json spec;
  spec["states"] = json::object();
  spec["states"]["x1"] = box(-o.state_half_width(0), o.state_half_width(0));
  spec["states"]["x2"] = box(-o.state_half_width(1), o.state_half_width(1));
  spec["exclude"] = json::object();
  spec["exclude"]["x1"] = box(-o.exclude_half_width(0), o.exclude_half_width(0));
  spec["exclude"]["x2"] = box(-o.exclude_half_width(1), o.exclude_half_width(1));
  spec["params"] = {{"alpha", box(d.alpha_lo, d.alpha_hi)}, {"beta", box(d.beta_lo, d.beta_hi)}};
  spec["constants"] = {{"k1", k(0)}, {"k2", k(1)}, {"g", process_noise}};
  spec["drift"] = json::array({"x2", "alpha*x2 + beta*(-k1*x1 - k2*x2)"});
  spec["diffusion"] = json::array({json::array({"0"}), json::array({"g"})});
  spec["P"] = matrix_json(P);
  spec["q"] = json::array({q(0), q(1)});
  return spec;
}

json ismc_spec(const MotorDesign& d, const Eigen::Vector2d& k, const Eigen::Vector3d& S, const Eigen::Matrix2d& P,
               const Eigen::Vector2d& q, double epsilon, const Eigen::Vector2d& delta_xc, double process_noise,
               const MotorSpecOptions& o) {
  const double w = std::numbers::pi / d.cycle.period;
  const double trace = 0.5 * P(1, 1) * process_noise * process_noise;
  // Boundary layer of the runtime law: (P[x̃])_2 contains 0 when |m| ≤ |p21| δ1 + |p22| δ2.
  const double layer = std::abs(P(1, 0)) * delta_xc(0) + std::abs(P(1, 1)) * delta_xc(1);
  json spec;
  spec["states"] = json::object();
  spec["states"]["e1"] = box(-o.error_half_width(0), o.error_half_width(0));
  spec["states"]["e2"] = box(-o.error_half_width(1), o.error_half_width(1));
  spec["params"] = {{"alpha", box(d.alpha_lo, d.alpha_hi)},
                    {"beta", box(d.beta_lo, d.beta_hi)},
                    {"t", box(0.0, d.cycle.period)}};
  spec["constants"] = {{"k1", k(0)},      {"k2", k(1)},         {"cw", S(1) - k(1)}, {"ca", S(2)},
                       {"p11", P(0, 0)},  {"p12", P(0, 1)},     {"p22", P(1, 1)},    {"q1", q(0)},
                       {"q2", q(1)},      {"eps", epsilon},     {"T", trace},        {"W", d.cycle.peak_rate},
                       {"w", w},          {"alo", d.alpha_lo},  {"ahi", d.alpha_hi}, {"blo", d.beta_lo},
                       {"bhi", d.beta_hi}, {"layer", layer},    {"g", process_noise}};
  // Sub-expressions (the grammar has no let-binding: they are substituted textually).
  const std::string wd = "(W*sin(w*t)^2)";
  const std::string wdd = "(W*w*sin(2*w*t))";
  const std::string m = "(p12*e1 + p22*e2)";
  const std::string g1 = "(p11*e1 + p12*e2)";
  const std::string y = "(e2 + " + wd + ")";
  const std::string r = "(-k1*e1 - k2*e2 + cw*" + wd + " + ca*" + wdd + ")";
  const std::string n = "(-" + g1 + "*e2 - q1*abs(e1) - q2*abs(e2) - T)";
  const std::string hp = "(" + n + "/" + m + " + " + wdd + " - min(alo*" + y + ", ahi*" + y + "))";
  const std::string hm = "(" + n + "/" + m + " + " + wdd + " - max(alo*" + y + ", ahi*" + y + "))";
  const std::string us_neg = "(max(" + hp + "/blo, " + hp + "/bhi) - " + r + " + 2*eps)";
  const std::string us_pos = "(min(" + hm + "/blo, " + hm + "/bhi) - " + r + " - 2*eps)";
  const std::string us = "((1 - sign(" + m + "))/2*" + us_neg + " + (1 + sign(" + m + "))/2*" + us_pos + ")";
  spec["drift"] = json::array({"e2", "alpha*" + y + " + beta*(" + r + " + " + us + ") - " + wdd});
  spec["diffusion"] = json::array({json::array({"0"}), json::array({"g"})});
  spec["P"] = matrix_json(P);
  spec["q"] = json::array({q(0), q(1)});
  spec["constraints"] = json::array({"layer - abs(" + m + ")"});
  return spec;
}

}  // namespace sliver::runtime
