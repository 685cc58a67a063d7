#include "runtime/scenario.hpp"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "numerics/decimal.hpp"
#include "numerics/json_input.hpp"
#include "runtime/adaptive_smc.hpp"
#include "runtime/cart_pendulum_plant.hpp"
#include "runtime/dnn_experiments.hpp"
#include "runtime/law_classical_smc.hpp"
#include "runtime/law_ismc.hpp"
#include "runtime/law_levant.hpp"
#include "runtime/law_super_twisting.hpp"
#include "runtime/law_state_feedback.hpp"
#include "runtime/linear_tools.hpp"
#include "runtime/observer_ismo.hpp"
#include "runtime/observer_least_squares.hpp"
#include "runtime/pendulum_scenario.hpp"
#include "runtime/plant_adapters.hpp"
#include "runtime/plant_integrator_chain.hpp"
#include "synthesis/undecided.hpp"

namespace sliver::runtime {
namespace {

using nlohmann::json;

// Reads the keys of one JSON object, checks types and finiteness, and reports unknown keys.
class Params {
 public:
  Params(const json& j, std::string where) : where_(std::move(where)) {
    if (j.is_null()) return;
    if (!j.is_object()) throw ScenarioError(where_ + " must be a JSON object");
    j_ = j;
  }
  bool has(const std::string& key) const { return j_.contains(key); }
  double number(const std::string& key, double fallback) {
    used_.insert(key);
    if (!j_.contains(key)) return fallback;
    return to_number(j_.at(key), key);
  }
  double required(const std::string& key) {
    if (!j_.contains(key)) throw ScenarioError(where_ + ": missing \"" + key + "\"");
    return number(key, 0.0);
  }
  double positive(const std::string& key, double fallback) {
    const double v = number(key, fallback);
    if (!(v > 0)) throw ScenarioError(where_ + ": \"" + key + "\" must be positive");
    return v;
  }
  double required_positive(const std::string& key) {
    const double v = required(key);
    if (!(v > 0)) throw ScenarioError(where_ + ": \"" + key + "\" must be positive");
    return v;
  }
  std::vector<double> vector(const std::string& key, std::size_t size, std::vector<double> fallback,
                             bool required_key = false) {
    used_.insert(key);
    if (!j_.contains(key)) {
      if (required_key) throw ScenarioError(where_ + ": missing \"" + key + "\"");
      return fallback;
    }
    const json& a = j_.at(key);
    if (!a.is_array() || (size != 0 && a.size() != size))
      throw ScenarioError(where_ + ": \"" + key + "\" must be an array of " + std::to_string(size) + " numbers");
    std::vector<double> out;
    for (const auto& v : a) out.push_back(to_number(v, key));
    return out;
  }
  std::pair<double, double> range(const std::string& key, std::pair<double, double> fallback) {
    if (!j_.contains(key)) {
      used_.insert(key);
      return fallback;
    }
    const auto v = vector(key, 2, {});
    if (!(v[0] <= v[1])) throw ScenarioError(where_ + ": \"" + key + "\" must be [lo, hi] with lo ≤ hi");
    return {v[0], v[1]};
  }
  std::string string(const std::string& key, const std::string& fallback) {
    used_.insert(key);
    if (!j_.contains(key)) return fallback;
    if (!j_.at(key).is_string()) throw ScenarioError(where_ + ": \"" + key + "\" must be a string");
    return j_.at(key).get<std::string>();
  }
  void ignore(const std::string& key) { used_.insert(key); }
  // The whole object, for a factory that checks its own keys.
  json take_all() {
    for (const auto& [key, value] : j_.items()) used_.insert(key);
    return j_;
  }
  void finish() const {
    try {
      require_known_keys(j_, used_, where_);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(e.what());
    }
  }

 private:
  double to_number(const json& v, const std::string& key) const {
    if (!v.is_number()) throw ScenarioError(where_ + ": \"" + key + "\" must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw ScenarioError(where_ + ": \"" + key + "\" is not finite");
    return d;
  }
  json j_ = json::object();
  std::string where_;
  std::set<std::string> used_;
};

std::string object_name(const json& j, const std::string& where) {
  if (j.is_string()) return j.get<std::string>();
  if (!j.is_object() || !j.contains("name") || !j.at("name").is_string())
    throw ScenarioError(where + " needs a \"name\"");
  return j.at("name").get<std::string>();
}

json object_params(const json& j) {
  if (!j.is_object()) return json::object();
  json p = j;
  p.erase("name");
  return p;
}

struct MotorParts {
  plants::MotorRigParams params;
  plants::DrivingCycle cycle;
  std::vector<double> x0;
};

MotorParts read_motor(Params& p) {
  MotorParts m;
  auto& r = m.params;
  r.inertia = p.positive("inertia", r.inertia);
  r.damping = p.number("damping", r.damping);
  r.static_friction = p.number("static_friction", r.static_friction);
  r.friction_compensation = p.number("friction_compensation", r.friction_compensation);
  r.torque_limit = p.positive("torque_limit", r.torque_limit);
  std::tie(r.alpha_lo, r.alpha_hi) = p.range("alpha_box", {r.alpha_lo, r.alpha_hi});
  std::tie(r.beta_lo, r.beta_hi) = p.range("beta_box", {r.beta_lo, r.beta_hi});
  if (!(r.beta_lo > 0)) throw ScenarioError("plant: \"beta_box\" must be positive");
  r.process_noise = p.number("process_noise", r.process_noise);
  r.measurement_noise = p.number("measurement_noise", r.measurement_noise);
  if (r.process_noise < 0 || r.measurement_noise < 0) throw ScenarioError("plant: noise levels must be ≥ 0");
  m.cycle.peak_rate = p.number("peak_rate", m.cycle.peak_rate);
  m.cycle.period = p.positive("cycle_period", m.cycle.period);
  m.x0 = p.vector("x0", 2, {0.0, 0.0});
  return m;
}

MotorDesign read_design(Params& lp, const MotorParts& m) {
  MotorDesign d;
  d.alpha_lo = m.params.alpha_lo;
  d.alpha_hi = m.params.alpha_hi;
  d.beta_lo = m.params.beta_lo;
  d.beta_hi = m.params.beta_hi;
  d.alpha_nominal = lp.number("nominal_alpha", d.alpha_nominal);
  d.beta_nominal = lp.positive("nominal_beta", d.beta_nominal);
  d.friction_compensation = m.params.friction_compensation;
  std::tie(d.friction_lo, d.friction_hi) =
      lp.range("friction_box", {0.0, 2.0 * m.params.friction_compensation});
  d.cycle = m.cycle;
  return d;
}

LuenbergerObserver make_observer(Params& lp, const MotorDesign& d, const MotorParts& m) {
  // Extended-state Luenberger observer (nominal model plus a constant input disturbance δ, triple
  // pole): unbiased φ̂, ω̂ despite the nominal model's mismatch (docs/runtime.md).
  const double pole = lp.number("observer_pole", -40.0);
  if (!(pole < 0)) throw ScenarioError("law: \"observer_pole\" must be negative");
  return LuenbergerObserver(motor_eso_A(d.alpha_nominal, d.beta_nominal), motor_eso_B(d.beta_nominal),
                            Eigen::RowVector3d(1.0, 0.0, 0.0), place_motor_eso(d.alpha_nominal, d.beta_nominal, pole),
                            Eigen::Vector3d(m.x0[0], m.x0[1], 0.0), 2);
}

Eigen::Vector2d vec2(const std::vector<double>& v) { return Eigen::Vector2d(v[0], v[1]); }

}  // namespace

LoopProblem Scenario::certificate() const {
  if (!certificate_builder) throw std::invalid_argument("law \"" + law_name + "\" has no certificate");
  return certificate_builder();
}

std::vector<Monitor*> Scenario::monitor_pointers() const {
  std::vector<Monitor*> out;
  for (const auto& m : monitors) out.push_back(m.get());
  return out;
}

namespace {

Eigen::Matrix2d read_matrix2(const json& law, const std::string& key, const Eigen::Matrix2d& fallback) {
  if (!law.is_object() || !law.contains(key)) return fallback;
  const json& a = law.at(key);
  auto bad = [&] { return ScenarioError("law: \"" + key + "\" must be a 2 × 2 array of numbers"); };
  if (!a.is_array() || a.size() != 2) throw bad();
  Eigen::Matrix2d m;
  for (int i = 0; i < 2; ++i) {
    if (!a[static_cast<std::size_t>(i)].is_array() || a[static_cast<std::size_t>(i)].size() != 2) throw bad();
    for (int j = 0; j < 2; ++j) {
      const json& v = a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      if (!v.is_number() || !std::isfinite(v.get<double>())) throw bad();
      m(i, j) = v.get<double>();
    }
  }
  return m;
}

// The motor-rig laws share the design (nominal model, box, friction) and the observer.
struct MotorLawInput {
  Params& lp;
  const json& law_json;
  const MotorParts& m;
  MotorDesign d;
  LuenbergerObserver obs;
};

// Lambdas below capture the design with an init-capture: clang 14 (the fuzz build) cannot capture a
// structured binding directly.
void build_state_feedback(Scenario& sc, MotorLawInput& in) {
  auto& [lp, law_json, m, d, obs] = in;
  const Eigen::Vector2d k = vec2(lp.vector("k", 2, {}, true));
  const auto s = lp.vector("S", 3, {});
  const Eigen::Vector3d S = s.empty() ? d.flat_feedforward(k) : Eigen::Vector3d(s[0], s[1], s[2]);
  const Eigen::Vector2d q = vec2(lp.vector("q", 2, {0.0, 0.0}));
  lp.ignore("P");
  lp.finish();
  // Default P: common to the whole parameter box (robust), so one certificate covers every (α, β).
  // Without one (a gain that does not stabilise every vertex) the loop runs uncertified.
  const Eigen::Matrix2d given = read_matrix2(law_json, "P", Eigen::Matrix2d::Zero());
  sc.controller = std::make_unique<StateFeedbackLaw>(d, k, S, std::move(obs));
  sc.certificate_builder = [d = d, plant = m.params, k, q, given] {
    const Eigen::Matrix2d P =
        given.isZero() ? motor_robust_lyapunov(k, d.alpha_lo, d.alpha_hi, d.beta_lo, d.beta_hi) : given;
    return state_feedback_problem(d, plant, k, P, q, MotorCertificateOptions{});
  };
}

void build_classical_smc(Scenario& sc, MotorLawInput& in) {
  Params& lp = in.lp;
  const double lambda = lp.required_positive("lambda");
  const double eta = lp.required("eta");
  if (eta < 0) throw ScenarioError("law \"classical-smc\": \"eta\" must be ≥ 0");
  const double band = lp.positive("reach_band", 0.05);
  lp.finish();
  sc.controller = std::make_unique<ClassicalSmcLaw>(in.d, lambda, eta, band, std::move(in.obs));
}

void build_ismc(Scenario& sc, MotorLawInput& in) {
  auto& [lp, law_json, m, d, obs] = in;
  IsmcParams ip;
  ip.k = vec2(lp.vector("k", 2, {}, true));
  ip.q = vec2(lp.vector("q", 2, {}, true));
  if (ip.q(0) <= 0 || ip.q(1) <= 0) throw ScenarioError("law \"ismc\": \"q\" must be positive");
  const auto s = lp.vector("S", 3, {});
  ip.S = s.empty() ? d.flat_feedforward(ip.k) : Eigen::Vector3d(s[0], s[1], s[2]);
  ip.epsilon = lp.number("epsilon", 0.01);
  if (ip.epsilon < 0) throw ScenarioError("law \"ismc\": \"epsilon\" must be ≥ 0");
  ip.delta_xc = vec2(lp.vector("delta_xc", 2, {1e-3, 0.05}));
  if (ip.delta_xc(0) < 0 || ip.delta_xc(1) < 0) throw ScenarioError("law \"ismc\": \"delta_xc\" must be ≥ 0");
  lp.ignore("P");
  lp.ignore("Q");
  lp.finish();
  Eigen::Matrix2d P = read_matrix2(law_json, "P", Eigen::Matrix2d::Zero());
  if (P.isZero()) {
    const Eigen::Matrix2d a_cl = motor_A(d.alpha_nominal) - motor_B(d.beta_nominal) * ip.k.transpose();
    try {
      P = lyapunov_AtP_PA(a_cl, read_matrix2(law_json, "Q", Eigen::Matrix2d::Identity()));
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(std::string("law \"ismc\": ") + e.what());
    } catch (const UndecidedAnswer& e) {  // the design needs a P: an undecided solve cannot give one
      throw ScenarioError(std::string("law \"ismc\": no P could be computed: ") + e.what());
    }
  }
  if (std::abs(P(0, 1) - P(1, 0)) > 1e-12 * P.norm() || P.determinant() <= 0 || P(0, 0) <= 0)
    throw ScenarioError("law \"ismc\": P must be symmetric positive definite");
  ip.P = P;
  ip.G_p = Eigen::Matrix2d::Zero();
  ip.G_p(1, 0) = m.params.process_noise;
  sc.certificate_builder = [d = d, plant = m.params, ip] { return ismc_problem(d, plant, ip, MotorCertificateOptions{}); };
  sc.controller = std::make_unique<IsmcLaw>(d, ip, std::move(obs));
}

// ---- higher-order sliding modes: the integrator chain, super-twisting, Levant's controllers ----

void build_integrator_chain(Scenario& sc, Params& pp) {
  plants::IntegratorChainParams ip;
  const double order = pp.number("order", ip.order);
  if (order < 1 || order > 4 || order != std::floor(order))
    throw ScenarioError("plant \"integrator-chain\": \"order\" must be an integer in 1..4");
  ip.order = static_cast<int>(order);
  ip.amplitude = pp.number("amplitude", ip.amplitude);
  ip.frequency = pp.number("frequency", ip.frequency);
  ip.bias = pp.number("bias", ip.bias);
  std::vector<double> fallback(ip.x0.begin(), ip.x0.begin() + ip.order);
  const auto x0 = pp.vector("x0", static_cast<std::size_t>(ip.order), fallback);
  std::copy(x0.begin(), x0.end(), ip.x0.begin());
  sc.plant = std::make_unique<IntegratorChainPlant>(ip);
}

void build_super_twisting(Scenario& sc, const json& law_json) {
  Params lp(object_params(law_json), "law \"super-twisting\"");
  SuperTwistingParams p;
  const std::string form = lp.string("form", "reduced");
  if (form != "reduced" && form != "full")
    throw ScenarioError("law \"super-twisting\": \"form\" must be \"reduced\" or \"full\"");
  p.reduced = form == "reduced";
  p.W = lp.required_positive("W");
  p.lambda = lp.required_positive("lambda");
  p.s0 = lp.positive("s0", p.s0);
  p.reach_band = lp.positive("reach_band", p.reach_band);
  lp.finish();
  sc.controller = std::make_unique<SuperTwistingLaw>(p);
}

void build_levant(Scenario& sc, const json& law_json) {
  Params lp(object_params(law_json), "law \"levant\"");
  LevantParams p;
  const auto* chain = dynamic_cast<const IntegratorChainPlant*>(sc.plant.get());
  const double r = lp.number("r", chain ? chain->params().order : 0);
  if (r < 1 || r > 4 || r != std::floor(r)) throw ScenarioError("law \"levant\": \"r\" must be an integer in 1..4");
  p.r = static_cast<int>(r);
  p.alpha = lp.required_positive("alpha");
  p.lipschitz = lp.positive("L", p.alpha + (chain ? chain->params().perturbation_bound() : 0.0));
  try {
    p.scheme = differentiator_scheme(lp.string("differentiator", "euler"));
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(std::string("law \"levant\": \"differentiator\": ") + e.what());
  }
  p.reach_band = lp.positive("reach_band", p.reach_band);
  lp.finish();
  sc.controller = std::make_unique<LevantLaw>(p);
}

// ---- registries ------------------------------------------------------------------------------

struct BuildContext {
  Scenario& sc;
  std::optional<MotorParts> motor;  // set by the motor-rig plant
};

// Paper 003: the two-input cart pendulum (x0 default [0, π/9, 0, 0]) and its boundary-layer laws
// (defaults: the paper's example).
void build_cart_pendulum(BuildContext& c, Params& pp) {
  plants::CartPendulumParams cp;
  cp.cart_mass = pp.positive("M", cp.cart_mass);
  cp.pendulum_mass = pp.positive("m", cp.pendulum_mass);
  cp.length = pp.positive("l", cp.length);
  cp.gravity = pp.number("g", cp.gravity);
  cp.disturbance = pp.number("disturbance", cp.disturbance);
  c.sc.plant = std::make_unique<CartPendulumPlant>(cp, pp.vector("x0", 4, {0.0, 0.3490658503988659, 0.0, 0.0}));
}

void build_boundary_layer(BuildContext& c, const json& law_json) {
  const auto* plant = dynamic_cast<const CartPendulumPlant*>(c.sc.plant.get());
  if (!plant) throw ScenarioError("law \"boundary-layer-smc\" needs plant \"cart-pendulum\"");
  Params lp(object_params(law_json), "law \"boundary-layer-smc\"");
  BoundaryLayerGains g;
  const std::string layer = lp.string("layer", "state-dependent");
  if (layer != "state-dependent" && layer != "constant")
    throw ScenarioError("law \"boundary-layer-smc\": \"layer\" must be \"state-dependent\" or \"constant\"");
  g.state_dependent = layer == "state-dependent";
  for (auto [key, value] : {std::pair<const char*, double*>{"gamma1", &g.gamma1}, {"gamma1_prime", &g.gamma1_prime},
                            {"a", &g.a}, {"c", &g.c}, {"sigma", &g.sigma}, {"gamma", &g.gamma}, {"delta", &g.delta}})
    *value = lp.positive(key, *value);
  for (auto [key, value] : {std::pair<const char*, double*>{"delta1", &g.delta1}, {"delta2", &g.delta2},
                            {"delta3", &g.delta3}, {"eta1", &g.eta1}, {"eta_y", &g.eta_y}, {"eta_theta", &g.eta_theta},
                            {"eta_s", &g.eta_s}, {"eta0", &g.eta0}}) {
    *value = lp.number(key, *value);
    if (*value < 0) throw ScenarioError("law \"boundary-layer-smc\": \"" + std::string(key) + "\" must be ≥ 0");
  }
  if (!(g.delta3 * g.c > 0)) throw ScenarioError("law \"boundary-layer-smc\": \"delta3\" must be positive");
  const auto sigma = lp.vector("Sigma", 2, {-0.6, -0.6});
  if (!(sigma[0] < 0 && sigma[1] < 0)) throw ScenarioError("law \"boundary-layer-smc\": \"Sigma\" must be negative");
  Eigen::Matrix2d omega_star_default;
  omega_star_default << -3.4, -3.4, 4.0, -4.0;
  lp.ignore("Omega_star");
  const double gamma3 = lp.positive("gamma3", 0.1);
  const double band = lp.positive("reach_band", 0.02);
  lp.finish();
  BoundaryLayerDesign d;
  try {
    d = make_boundary_layer_design(plant->params(), Eigen::Vector2d(sigma[0], sigma[1]).asDiagonal(),
                                   read_matrix2(law_json, "Omega_star", omega_star_default), gamma3);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(std::string("law \"boundary-layer-smc\": ") + e.what());
  } catch (const UndecidedAnswer& e) {
    throw ScenarioError(std::string("law \"boundary-layer-smc\": ") + e.what());
  }
  c.sc.controller = std::make_unique<BoundaryLayerSmcLaw>(d, g, band, plant->second_input());
}

using PlantFactory = std::function<void(BuildContext&, Params&)>;
using LawFactory = std::function<void(BuildContext&, const json&)>;
using MonitorFactory = std::function<std::unique_ptr<Monitor>(Params&, const MotorDesign&, const MotorParts&)>;

template <class Map>
std::string joined(const Map& m) {
  std::string out;
  for (const auto& [name, factory] : m) out += (out.empty() ? "" : ", ") + name;
  return out;
}

const std::map<std::string, PlantFactory>& plant_registry() {
  static const std::map<std::string, PlantFactory> m = {
      {"motor-rig",
       [](BuildContext& c, Params& pp) {
         c.motor = read_motor(pp);
         c.sc.plant = std::make_unique<MotorRigPlant>(c.motor->params, c.motor->cycle, c.motor->x0);
       }},
      {"ito-scalar",
       [](BuildContext& c, Params& pp) {
         plants::ItoScalarParams ip;
         ip.p = pp.number("p", ip.p);
         ip.x0 = pp.number("x0", ip.x0);
         c.sc.plant = std::make_unique<ItoScalarPlant>(ip);
       }},
      {"adaptive-tutorial",
       [](BuildContext& c, Params& pp) {
         plants::AdaptiveTutorialParams tp;
         tp.sigma0 = pp.number("sigma0", tp.sigma0);
         tp.gamma = pp.positive("gamma", tp.gamma);
         tp.psi_bias = pp.number("psi_bias", tp.psi_bias);
         tp.psi_slow = pp.number("psi_slow", tp.psi_slow);
         tp.psi_fast = pp.number("psi_fast", tp.psi_fast);
         tp.slow_period = pp.positive("slow_period", tp.slow_period);
         tp.fast_period = pp.positive("fast_period", tp.fast_period);
         c.sc.plant = std::make_unique<AdaptiveTutorialPlant>(tp);
       }},
      {"cart-pendulum", build_cart_pendulum},
      {"integrator-chain", [](BuildContext& c, Params& pp) { build_integrator_chain(c.sc, pp); }},
      {"furuta", [](BuildContext& c, Params&) { c.sc.plant = furuta_experiment(c.sc.options.horizon).plant; }},
      {"ozonation", [](BuildContext& c, Params&) { c.sc.plant = ozonation_experiment(c.sc.options.horizon).plant; }},
      {"electropneumatic",
       [](BuildContext& c, Params& pp) {
         plants::ElectropneumaticParams ep;
         ep.mass = pp.positive("mass", ep.mass);
         ep.nominal_mass = pp.positive("nominal_mass", ep.nominal_mass);
         ep.flow_scale = pp.positive("flow_scale", ep.flow_scale);
         ep.supply_pressure = pp.positive("supply_pressure", ep.supply_pressure);
         ep.viscous_friction = pp.number("viscous_friction", ep.viscous_friction);
         ep.dry_friction = pp.number("dry_friction", ep.dry_friction);
         ep.external_force = pp.number("external_force", ep.external_force);
         ep.max_orifice_area = pp.positive("max_orifice_area", ep.max_orifice_area);
         const double amplitude = pp.number("reference_amplitude", 0.2);
         const double period = pp.positive("reference_period", 3.0);
         if (std::abs(amplitude) >= 0.5 * ep.stroke) throw ScenarioError("plant: reference leaves the stroke");
         c.sc.plant = std::make_unique<ElectropneumaticPlant>(ep, amplitude, period);
       }},
      {"inverted-pendulum", [](BuildContext& c, Params& pp) { c.sc.plant = pendulum_plant_from_json(pp.take_all()); }},
  };
  return m;
}

using MotorLawBuilder = void (*)(Scenario&, MotorLawInput&);

LawFactory motor_law(const std::string& law, MotorLawBuilder build) {
  return [law, build](BuildContext& c, const json& law_json) {
    if (!c.motor) throw ScenarioError("law \"" + law + "\" needs plant \"motor-rig\"");
    Params lp(object_params(law_json), "law \"" + law + "\"");
    MotorDesign d = read_design(lp, *c.motor);
    MotorLawInput in{lp, law_json, *c.motor, d, make_observer(lp, d, *c.motor)};
    build(c.sc, in);
  };
}

using GainFactory = std::unique_ptr<AdaptiveGain> (*)(Params&);

LawFactory adaptive_law(const std::string& law, GainFactory build_gain) {
  return [law, build_gain](BuildContext& c, const json& law_json) {
    Scenario& sc = c.sc;
    Params lp(object_params(law_json), "law \"" + law + "\"");
    std::unique_ptr<AdaptiveGain> gain = build_gain(lp);
    const double factor = lp.positive("epsilon_factor", sc.plant_name == "electropneumatic" ? 4.0 : 2.0);
    std::unique_ptr<SlidingChannel> channel;
    if (sc.plant_name == "adaptive-tutorial") {
      channel = std::make_unique<DirectChannel>(lp.positive("nominal_gamma", 1.0));
    } else if (const auto* plant = dynamic_cast<const ElectropneumaticPlant*>(sc.plant.get())) {
      const double lambda = lp.positive("surface_lambda", 33.0);
      channel = std::make_unique<ElectropneumaticChannel>(plant->params(), lambda, plant->amplitude(), plant->period());
    } else {
      throw ScenarioError("law \"" + law + "\" needs plant \"adaptive-tutorial\" or \"electropneumatic\"");
    }
    lp.finish();
    sc.controller = std::make_unique<AdaptiveSmcController>(std::move(gain), std::move(channel), factor);
  };
}

const std::map<std::string, LawFactory>& law_registry() {
  static const std::map<std::string, LawFactory> m = {
      {"state-feedback", motor_law("state-feedback", build_state_feedback)},
      {"classical-smc", motor_law("classical-smc", build_classical_smc)},
      {"ismc", motor_law("ismc", build_ismc)},
      {"huang", adaptive_law("huang",
                             [](Params& lp) -> std::unique_ptr<AdaptiveGain> {
                               return std::make_unique<HuangGain>(lp.required_positive("K0"), lp.required_positive("Kbar"));
                             })},
      {"lee-utkin", adaptive_law("lee-utkin",
                                 [](Params& lp) -> std::unique_ptr<AdaptiveGain> {
                                   return std::make_unique<LeeUtkinGain>(lp.required_positive("Kbar"),
                                                                         lp.required_positive("K1"),
                                                                         lp.required_positive("lambda"));
                                 })},
      {"plestan-1", adaptive_law("plestan-1",
                                 [](Params& lp) -> std::unique_ptr<AdaptiveGain> {
                                   return std::make_unique<PlestanAlgorithm1Gain>(
                                       lp.required_positive("K0"), lp.required_positive("Kbar1"),
                                       lp.required_positive("Kbar3"), lp.required_positive("Tf"));
                                 })},
      {"plestan-2", adaptive_law("plestan-2",
                                 [](Params& lp) -> std::unique_ptr<AdaptiveGain> {
                                   return std::make_unique<PlestanAlgorithm2Gain>(lp.required_positive("K0"),
                                                                                  lp.required_positive("Kbar"),
                                                                                  lp.required_positive("mu"));
                                 })},
      {"boundary-layer-smc", build_boundary_layer},
      {"tsm", [](BuildContext& c, const json& j) { c.sc.controller = pendulum_law_from_json("tsm", object_params(j), c.sc.plant.get()); }},
      {"ftsm", [](BuildContext& c, const json& j) { c.sc.controller = pendulum_law_from_json("ftsm", object_params(j), c.sc.plant.get()); }},
      {"smc-dd", [](BuildContext& c, const json& j) { c.sc.controller = pendulum_law_from_json("smc-dd", object_params(j), c.sc.plant.get()); }},
      {"super-twisting", [](BuildContext& c, const json& j) { build_super_twisting(c.sc, j); }},
      {"levant", [](BuildContext& c, const json& j) { build_levant(c.sc, j); }},
      {"hosm-neuro",
       [](BuildContext& c, const json& j) { c.sc.controller = build_hosm_neuro_law(c.sc.plant_name, c.sc.options.horizon, j); }},
      {"none",
       [](BuildContext& c, const json& law_json) {
         Params lp(object_params(law_json), "law \"none\"");
         lp.finish();
         c.sc.controller = std::make_unique<ZeroController>();
       }},
  };
  return m;
}

const std::map<std::string, MonitorFactory>& monitor_registry() {
  static const std::map<std::string, MonitorFactory> m = {
      {"ismo",
       [](Params& mp, const MotorDesign& d, const MotorParts& motor) -> std::unique_ptr<Monitor> {
         IsmoParams ip;
         ip.q = mp.positive("q", ip.q);
         ip.gain_weight = mp.positive("gain_weight", ip.gain_weight);
         ip.epsilon = mp.number("epsilon", ip.epsilon);
         ip.delta_y = mp.number("delta_y", 3.0 * motor.params.measurement_noise);
         ip.delta_e2 = mp.number("delta_e2", ip.delta_e2);
         ip.h_max = mp.positive("h_max", ip.h_max);
         ip.gamma = mp.number("gamma", ip.gamma);
         ip.filter_time = mp.positive("filter_time", ip.filter_time);
         ip.nu0 = mp.positive("nu0", ip.nu0);
         ip.alpha0 = mp.number("alpha0", d.alpha_nominal);
         ip.beta0 = mp.positive("beta0", d.beta_nominal);
         ip.x0 = vec2(mp.vector("x0", 2, motor.x0));
         ip.process_noise = motor.params.process_noise;
         ip.measurement_noise = motor.params.measurement_noise;
         return std::make_unique<IsmoMonitor>(d, ip);
       }},
      {"least-squares",
       [](Params& mp, const MotorDesign& d, const MotorParts& motor) -> std::unique_ptr<Monitor> {
         LeastSquaresParams lp;
         lp.pole = mp.number("pole", lp.pole);
         if (!(lp.pole < 0)) throw ScenarioError("monitor \"least-squares\": \"pole\" must be negative");
         lp.filter_bandwidth = mp.positive("filter_bandwidth", lp.filter_bandwidth);
         lp.cycle = mp.positive("cycle", motor.cycle.period);
         lp.alpha0 = mp.number("alpha0", d.alpha_nominal);
         lp.beta0 = mp.positive("beta0", d.beta_nominal);
         lp.x0 = vec2(mp.vector("x0", 2, motor.x0));
         return std::make_unique<LeastSquaresMonitor>(d, lp);
       }},
  };
  return m;
}

template <class Map>
std::vector<std::string> names_of(const Map& m) {
  std::vector<std::string> out;
  for (const auto& [name, factory] : m) out.push_back(name);
  return out;
}

}  // namespace

std::vector<std::string> scenario_plant_names() { return names_of(plant_registry()); }
std::vector<std::string> scenario_law_names() { return names_of(law_registry()); }
std::vector<std::string> scenario_monitor_names() { return names_of(monitor_registry()); }
json parse_scenario_text(std::string_view text) {
  try {
    // The strict reader (duplicate keys, NUL bytes, invalid UTF-8, numbers beyond a double); the
    // decimal texts it keeps become the nearest doubles.
    return json(restore_numbers(parse_json_keeping_decimals(text)));
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(std::string("not valid JSON: ") + e.what());
  }
}

json read_scenario_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError("cannot read scenario file " + path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return parse_scenario_text(buffer.str());
  } catch (const ScenarioError& e) {
    throw ScenarioError("scenario " + path + " is " + e.what());
  }
}

static Scenario build_scenario_checked(const json& j, bool allow_long);

Scenario build_scenario(const json& j, bool allow_long) {
  try {
    return build_scenario_checked(j, allow_long);
  } catch (const json::exception& e) {  // a value of the wrong JSON type somewhere
    throw ScenarioError(std::string("scenario: ") + e.what());
  }
}

static Scenario build_scenario_checked(const json& j, bool allow_long) {
  if (!j.is_object()) throw ScenarioError("scenario must be a JSON object");
  Params top(j, "scenario");
  top.ignore("plant");
  top.ignore("law");
  top.ignore("monitors");
  top.ignore("comment");
  Scenario sc;
  if (!j.contains("plant")) throw ScenarioError("scenario: missing \"plant\"");
  if (!j.contains("law")) throw ScenarioError("scenario: missing \"law\"");
  sc.plant_name = object_name(j.at("plant"), "plant");
  sc.law_name = object_name(j.at("law"), "law");

  SimOptions& o = sc.options;
  o.sample_time = top.required("Ts");
  if (!(o.sample_time > 0)) throw ScenarioError("scenario: \"Ts\" must be positive");
  o.horizon = top.required("horizon");
  if (!(o.horizon > 0)) throw ScenarioError("scenario: \"horizon\" must be positive");
  const double seed = top.number("seed", 1.0);
  if (seed < 0 || seed != std::floor(seed) || seed > 9.007199254740992e15)
    throw ScenarioError("scenario: \"seed\" must be a non-negative integer");
  o.seed = static_cast<std::uint64_t>(seed);
  const double substeps = top.number("substeps", 4.0);
  if (substeps < 1 || substeps != std::floor(substeps) || substeps > 1e6)
    throw ScenarioError("scenario: \"substeps\" must be a positive integer");
  o.substeps = static_cast<int>(substeps);
  const double samples = o.horizon / o.sample_time;
  if (!(samples <= kMaxSamplesAllowed))
    throw ScenarioError("scenario: \"horizon\" / \"Ts\" is more than 1e15 samples");
  if (!allow_long && (samples > kMaxSamples || samples * substeps > kMaxSteps))
    throw ScenarioError("scenario: \"horizon\" / \"Ts\" is " + format_double(std::ceil(samples)) +
                        " samples of " + std::to_string(o.substeps) +
                        " steps (limits 1e8 samples, 1e9 steps; allow a long run explicitly: simulate --allow-long)");
  const std::string integrator = top.string("integrator", "rk4");
  if (integrator == "rk4")
    o.integrator = Integrator::rk4;
  else if (integrator == "dopri5")
    o.integrator = Integrator::dopri5;
  else
    throw ScenarioError("scenario: unknown integrator \"" + integrator + "\" (rk4, dopri5)");
  // Below about 1e-14 the error estimate of dopri5 is rounding noise: the step size would shrink
  // without end instead of meeting the tolerance.
  o.abs_tol = top.number("abs_tol", o.abs_tol);
  if (!(o.abs_tol >= 1e-14 && o.abs_tol <= 1)) throw ScenarioError("scenario: \"abs_tol\" must be in [1e-14, 1]");
  o.rel_tol = top.number("rel_tol", o.rel_tol);
  if (!(o.rel_tol >= 1e-14 && o.rel_tol <= 1)) throw ScenarioError("scenario: \"rel_tol\" must be in [1e-14, 1]");
  if (j.contains("saturation")) {
    const auto [lo, hi] = top.range("saturation", {0.0, 0.0});
    if (!(lo < hi)) throw ScenarioError("scenario: \"saturation\" must be [lo, hi] with lo < hi");
    o.input_lo = lo;
    o.input_hi = hi;
  }
  o.record_interval = top.number("record_interval", std::max(o.sample_time, o.horizon / 20000.0));
  if (o.record_interval < 0) throw ScenarioError("scenario: \"record_interval\" must be ≥ 0");
  o.divergence_bound = top.positive("divergence_bound", o.divergence_bound);
  top.finish();

  // Plant, law, monitors: each looked up in its registry.
  BuildContext ctx{sc, {}};
  const auto& plants = plant_registry();
  const auto plant = plants.find(sc.plant_name);
  if (plant == plants.end())
    throw ScenarioError("unknown plant \"" + sc.plant_name + "\" (" + joined(plants) + ")");
  Params pp(object_params(j.at("plant")), "plant \"" + sc.plant_name + "\"");
  plant->second(ctx, pp);
  pp.finish();

  const auto& laws = law_registry();
  const auto law = laws.find(sc.law_name);
  if (law == laws.end()) throw ScenarioError("unknown law \"" + sc.law_name + "\" (" + joined(laws) + ")");
  law->second(ctx, j.at("law"));

  if (j.contains("monitors")) {
    const json& ms = j.at("monitors");
    if (!ms.is_array()) throw ScenarioError("scenario: \"monitors\" must be an array");
    const auto& monitors = monitor_registry();
    for (const auto& mj : ms) {
      const std::string name = object_name(mj, "monitor");
      const auto monitor = monitors.find(name);
      if (monitor == monitors.end())
        throw ScenarioError("unknown monitor \"" + name + "\" (" + joined(monitors) + ")");
      if (!ctx.motor) throw ScenarioError("monitor \"" + name + "\" needs plant \"motor-rig\"");
      Params mp(object_params(mj), "monitor \"" + name + "\"");
      MotorDesign d = read_design(mp, *ctx.motor);
      sc.monitors.push_back(monitor->second(mp, d, *ctx.motor));
      mp.finish();
    }
  }
  return sc;
}

}  // namespace sliver::runtime
