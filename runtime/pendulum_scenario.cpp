#include "runtime/pendulum_scenario.hpp"

#include <cmath>
#include <set>

#include "runtime/scenario.hpp"

namespace sliver::runtime {
namespace {

using nlohmann::json;

// Strict reader of one flat JSON object of numbers (and a few arrays).
class Keys {
 public:
  Keys(const json& j, std::string where) : j_(j.is_null() ? json::object() : j), where_(std::move(where)) {
    if (!j_.is_object()) throw ScenarioError(where_ + " must be a JSON object");
  }
  double number(const std::string& key, double fallback) {
    used_.insert(key);
    if (!j_.contains(key)) return fallback;
    return to_number(j_.at(key), key);
  }
  double positive(const std::string& key, double fallback) {
    const double v = number(key, fallback);
    if (!(v > 0)) throw ScenarioError(where_ + ": \"" + key + "\" must be positive");
    return v;
  }
  double nonnegative(const std::string& key, double fallback) {
    const double v = number(key, fallback);
    if (!(v >= 0)) throw ScenarioError(where_ + ": \"" + key + "\" must be >= 0");
    return v;
  }
  template <std::size_t N>
  std::array<double, N> array(const std::string& key, std::array<double, N> fallback) {
    used_.insert(key);
    if (!j_.contains(key)) return fallback;
    const json& a = j_.at(key);
    if (!a.is_array() || a.size() != N)
      throw ScenarioError(where_ + ": \"" + key + "\" must be an array of " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = to_number(a[i], key);
    return out;
  }
  bool boolean(const std::string& key, bool fallback) {
    used_.insert(key);
    if (!j_.contains(key)) return fallback;
    if (!j_.at(key).is_boolean()) throw ScenarioError(where_ + ": \"" + key + "\" must be true or false");
    return j_.at(key).get<bool>();
  }
  void finish() const {
    for (const auto& [key, value] : j_.items())
      if (key != "name" && !used_.count(key)) throw ScenarioError(where_ + ": unknown key \"" + key + "\"");
  }

 private:
  double to_number(const json& v, const std::string& key) const {
    if (!v.is_number()) throw ScenarioError(where_ + ": \"" + key + "\" must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw ScenarioError(where_ + ": \"" + key + "\" is not finite");
    return d;
  }
  json j_;
  std::string where_;
  std::set<std::string> used_;
};

bool is_odd_integer(double v) { return v == std::floor(v) && std::fmod(std::fabs(v), 2.0) == 1.0; }

}  // namespace

PendulumPlantOptions pendulum_plant_options(const json& params) {
  Keys k(params, "plant \"inverted-pendulum\"");
  PendulumPlantOptions o;
  o.params.cart_mass = k.positive("cart_mass", o.params.cart_mass);
  o.params.pole_mass = k.positive("pole_mass", o.params.pole_mass);
  o.params.half_length = k.positive("half_length", o.params.half_length);
  o.params.gravity = k.positive("gravity", o.params.gravity);
  o.reference.amplitude = k.number("reference_amplitude", o.reference.amplitude);
  o.reference.frequency = k.number("reference_frequency", o.reference.frequency);
  o.disturbance_amplitude = k.number("disturbance_amplitude", o.disturbance_amplitude);
  o.disturbance_frequency = k.number("disturbance_frequency", o.disturbance_frequency);
  o.x0 = k.array<2>("x0", o.x0);
  if (std::fabs(o.x0[0]) >= 1.5) throw ScenarioError("plant \"inverted-pendulum\": |x0[0]| must be below 1.5 rad");
  k.finish();
  return o;
}

std::unique_ptr<Plant> pendulum_plant_from_json(const json& params) {
  return std::make_unique<PendulumPlant>(pendulum_plant_options(params));
}

PendulumSmcParams pendulum_law_params(const std::string& law, const json& params, const Plant* plant) {
  const auto* pendulum = dynamic_cast<const PendulumPlant*>(plant);
  if (!pendulum) throw ScenarioError("law \"" + law + "\" needs plant \"inverted-pendulum\"");
  Keys k(params, "law \"" + law + "\"");
  PendulumSmcParams p;
  p.law = law;
  p.reference = pendulum->options().reference;
  p.p = k.number("p", p.p);
  p.q = k.number("q", p.q);
  if (!is_odd_integer(p.p) || !is_odd_integer(p.q) || !(p.q > 0 && p.q < p.p && p.p < 2 * p.q))
    throw ScenarioError("law \"" + law + "\": \"p\", \"q\" must be odd integers with 0 < q < p < 2q");
  p.alpha = law == "tsm" ? k.number("alpha", 0.0) : k.positive("alpha", p.alpha);
  if (law == "tsm" && p.alpha != 0) throw ScenarioError("law \"tsm\": \"alpha\" is 0 (use ftsm)");
  p.beta = law == "smc-dd" ? k.number("beta", 0.0) : k.positive("beta", p.beta);
  if (law == "smc-dd" && p.beta != 0) throw ScenarioError("law \"smc-dd\": \"beta\" is 0 (use ftsm)");
  p.disturbance_bound = k.nonnegative("L_d", p.disturbance_bound);
  p.delta = k.number("delta", p.delta);
  if (p.disturbance_bound + p.delta < 0) throw ScenarioError("law \"" + law + "\": \"L_d\" + \"delta\" must be >= 0");
  p.singular_floor = k.positive("singular_floor", p.singular_floor);
  p.theta_hat = k.array<3>("theta_hat", pendulum->theta());
  if (!(p.theta_hat[0] > std::fabs(p.theta_hat[2])) || !(p.theta_hat[1] > 0))
    throw ScenarioError("law \"" + law + "\": \"theta_hat\" needs theta1 > |theta3| and theta2 > 0");
  p.use_differentiator = k.boolean("differentiator", p.use_differentiator);
  p.icd.omega = k.positive("icd_omega", p.icd.omega);
  const auto gammas = k.array<3>("icd_gamma", {p.icd.gamma1, p.icd.gamma2, p.icd.gamma3});
  // Hurwitz test of s³ + γ3 s² + γ2 s + γ1 (Routh: all positive and γ3 γ2 > γ1).
  if (!(gammas[0] > 0 && gammas[1] > 0 && gammas[2] > 0 && gammas[2] * gammas[1] > gammas[0]))
    throw ScenarioError("law \"" + law + "\": \"icd_gamma\" must make s^3 + g3 s^2 + g2 s + g1 Hurwitz");
  p.icd.gamma1 = gammas[0];
  p.icd.gamma2 = gammas[1];
  p.icd.gamma3 = gammas[2];
  const double substeps = k.positive("icd_substeps", p.icd.substeps);
  if (substeps != std::floor(substeps) || substeps > 1e4)
    throw ScenarioError("law \"" + law + "\": \"icd_substeps\" must be a positive integer");
  p.icd.substeps = static_cast<int>(substeps);
  const auto x0 = pendulum->options().x0;
  p.icd_x0 = k.array<3>("icd_x0", {x0[0], x0[1], 0.0});
  p.reach_band = k.positive("reach_band", p.reach_band);
  k.finish();
  return p;
}

std::unique_ptr<Controller> pendulum_law_from_json(const std::string& law, const json& params, const Plant* plant) {
  return std::make_unique<PendulumSmcLaw>(pendulum_law_params(law, params, plant));
}

}  // namespace sliver::runtime
