#include "app/tune_spec.hpp"

#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "app/builtin_specs.hpp"
#include "verify/spec_json.hpp"
#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"
#include "numerics/tape.hpp"
#include "runtime/builtin_problems.hpp"
#include "runtime/scenario.hpp"
#include "runtime/simulate_run.hpp"

namespace sliver::app {
namespace {

namespace fs = std::filesystem;

// Paper 000's Itô example with a tunable drift gain: dx = -a x dt + p x dw, |p| <= 1.2, V = x^2/2.
// L V = x^2 (-a + p^2/2) < 0 off the origin iff a > 0.72; the amplitude sup |a x| over |x| <= 10
// is 10 a, so the optimum is a -> 0.72 from above (a closed form the tests check).
const char* kItoScalarGain = R"json({
  "problem": {
    "states": {"x": [-10, 10]},
    "exclude": {"x": [-0.01, 0.01]},
    "params": {"p": [-1.2, 1.2]},
    "constants": {"a": 1},
    "drift": ["-a*x"],
    "diffusion": [["p*x"]],
    "V": "0.5*x^2"
  },
  "gains": {"a": [0, 3]},
  "objective": {"kind": "amplitude", "expr": "a*x"}
})json";

// A sliding-mode law u = -k x - eta sign(x) for x' = a x + b u + d, a in [-1, 2], b in [1, 3],
// |d| <= 0.5, V = x^2/2, rate q = 0.05: F = (a - b k) x^2 - b eta |x| + d x + q |x|. The largest
// input amplitude sup |k x + eta sign x| over |x| <= 10 is 10 k + eta; the worst case a = 2, b = 1,
// d = 0.5 sign x gives F < 0 iff 10 (2 - k) < eta - 0.55 (for k <= 2), so every optimal gain pair
// needs exactly 10 k + eta = 20.55: the switching amplitude trades against the feedback gain.
const char* kSmcScalarAmplitude = R"json({
  "problem": {
    "states": {"x": [-10, 10]},
    "exclude": {"x": [-0.01, 0.01]},
    "params": {"a": [-1, 2], "b": [1, 3], "d": [-0.5, 0.5]},
    "constants": {"k": 1, "eta": 1},
    "drift": ["a*x + b*(-k*x - eta*sign(x)) + d"],
    "V": "0.5*x^2",
    "q": [0.05]
  },
  "gains": {"k": [0, 5], "eta": [0, 5]},
  "objective": {"kind": "amplitude", "expr": "k*x + eta*sign(x)"}
})json";

// The motor rig of paper 000 under u = -(k1 x1 + k2 x2) for every alpha in [-1.5, 4.5], beta in
// [30, 90] (builtin:motor-rig-gains): the gains that need the least input amplitude
// sup |k1 x1 + k2 x2| over the state box while the decrease condition is proved.
const char* kMotorRigInput = R"json({
  "problem": "builtin:motor-rig-gains",
  "gains": {"k1": [0, 3], "k2": [0, 3]},
  "objective": {"kind": "amplitude", "expr": "k1*x1 + k2*x2"}
})json";

// The same certificate, with a simulation cost: the RMS tracking error (rad) of one 8 s driving
// cycle of the simulated rig (runtime: state feedback with feedforward, encoder noise, friction)
// plus 0.02 s/(N m) times the chattering index (N m/s), which grows with the gains through the noise.
const char* kMotorRigTracking = R"json({
  "problem": "builtin:motor-rig-gains",
  "gains": {"k1": [0, 3], "k2": [0, 3]},
  "objective": {
    "kind": "simulation",
    "scenario": {"plant": {"name": "motor-rig"}, "law": {"name": "state-feedback", "k": [1, 1]},
                 "Ts": 0.001, "horizon": 8, "seed": 1},
    "bind": {"k1": "/law/k/0", "k2": "/law/k/1"},
    "metric": "rms_tracking_error + 0.02*chattering_index"
  },
  "search": {"evaluations": 300, "local_evaluations": 100}
})json";

// The rig with a much wider uncertainty, alpha in [-1.5, 30] and beta in [5, 90], where no gain in
// the box certifies every (alpha, beta): the gains whose certified part of that box (a paving per
// evaluation, tolerance 2) is the largest.
Json motor_rig_robust() {
  Json spec = parse_json_keeping_decimals(R"json({
  "gains": {"k1": [0.2, 3], "k2": [0.2, 3]},
  "objective": {"kind": "certified-box", "over": ["alpha", "beta"], "tolerance": 2},
  "search": {"global": "GN_DIRECT_L", "evaluations": 60}
})json");
  runtime::MotorRigRegulationSpec s;
  s.alpha = {"-1.5", "30"};
  s.beta = {"5", "90"};
  Json out = Json::object();
  out["problem"] = verify::problem_to_json(runtime::motor_rig_regulation_problem(s));
  for (const auto& [key, value] : spec.items()) out[key] = value;
  return out;
}

Json text_spec(const char* text) { return parse_json_keeping_decimals(text); }

const std::map<std::string, std::function<Json()>>& tune_specs() {
  static const std::map<std::string, std::function<Json()>> m = {
      {"ito-scalar-gain", [] { return text_spec(kItoScalarGain); }},
      {"motor-rig-input", [] { return text_spec(kMotorRigInput); }},
      {"motor-rig-tracking", [] { return text_spec(kMotorRigTracking); }},
      {"motor-rig-robust", motor_rig_robust},
      {"smc-scalar-amplitude", [] { return text_spec(kSmcScalarAmplitude); }}};
  return m;
}

std::string resolve(const std::string& path, const std::string& dir) {
  if (fs::path(path).is_absolute() || dir.empty()) return path;
  const fs::path local = fs::path(dir) / path;
  return fs::exists(local) ? local.string() : path;
}

double number(const Json& v, const std::string& what) {
  const double x = decimal_nearest(decimal_text(v, what));
  if (!std::isfinite(x)) throw std::invalid_argument(what + " must be a finite number");
  return x;
}

long integer(const Json& v, const std::string& what, long min, long max) {
  // nlohmann stores non-negative integers as unsigned: compare those as unsigned (no overflow).
  const bool in_range =
      v.is_number_unsigned()  ? (min <= 0 || v.get<unsigned long>() >= static_cast<unsigned long>(min)) &&
                                    v.get<unsigned long>() <= static_cast<unsigned long>(max)
      : v.is_number_integer() ? v.get<long>() >= min && v.get<long>() <= max
                              : false;
  if (!in_range)
    throw std::invalid_argument(what + " must be an integer from " + std::to_string(min) + " to " + std::to_string(max));
  return v.get<long>();
}

std::string text(const Json& v, const std::string& what) {
  if (!v.is_string() || is_decimal_number(v)) throw std::invalid_argument(what + " must be a string");
  return v.get<std::string>();
}

// Moves gain names that are constants of the problem into its parameters (their range is the
// search box, which the tuner replaces by a point for each candidate).
void make_gains_parameters(verify::ItoProblem& problem, const std::vector<synthesis::GainRange>& gains) {
  for (const auto& g : gains) {
    bool is_param = false;
    for (const auto& p : problem.params) is_param = is_param || p.name == g.name;
    if (is_param) continue;
    const auto c = problem.constants.find(g.name);
    if (c == problem.constants.end())
      throw std::invalid_argument("gain '" + g.name + "' is neither a parameter nor a constant of the problem");
    problem.constants.erase(c);
    problem.params.push_back({g.name, Interval(g.lower, g.upper), Interval(g.lower, g.upper)});
  }
}

// The simulation cost: the scenario with the gains written at their JSON pointers, run in memory.
synthesis::TuningObjective simulation_objective(const Json& o, const std::vector<synthesis::GainRange>& gains,
                                                const std::string& dir) {
  require_known_keys(o, {"kind", "scenario", "bind", "metric"}, "objective");
  if (!o.contains("scenario") || !o.contains("bind"))
    throw std::invalid_argument("the simulation objective needs 'scenario' and 'bind'");
  nlohmann::json scenario;
  if (o["scenario"].is_string())
    scenario = runtime::read_scenario_file(resolve(text(o["scenario"], "'scenario'"), dir));
  else
    scenario = nlohmann::json::parse(restore_numbers(o["scenario"]).dump());
  const std::string metric = o.contains("metric") ? text(o["metric"], "'metric'") : "rms_tracking_error";
  std::set<std::string> gain_names;
  for (const auto& g : gains) gain_names.insert(g.name);
  require_known_keys(o["bind"], gain_names, "bind");
  std::vector<nlohmann::json::json_pointer> pointers;
  for (const auto& g : gains) {
    if (!o["bind"].contains(g.name)) throw std::invalid_argument("'bind' has no JSON pointer for gain '" + g.name + "'");
    try {
      pointers.emplace_back(text(o["bind"][g.name], "bind '" + g.name + "'"));
    } catch (const nlohmann::json::exception& e) {
      throw std::invalid_argument("bind '" + g.name + "': " + e.what());
    }
  }
  // Check once, at the centre of the gain box, that the scenario builds and has the metric.
  auto with_gains = [scenario, pointers](const Eigen::VectorXd& k) {
    nlohmann::json s = scenario;
    for (std::size_t i = 0; i < pointers.size(); ++i) s[pointers[i]] = k[static_cast<Eigen::Index>(i)];
    return s;
  };
  Eigen::VectorXd centre(static_cast<Eigen::Index>(gains.size()));
  for (std::size_t i = 0; i < gains.size(); ++i) centre[static_cast<Eigen::Index>(i)] = 0.5 * (gains[i].lower + gains[i].upper);
  try {
    runtime::build_scenario(with_gains(centre));
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("objective scenario: ") + e.what());
  }
  // The cost: a metric's name or an expression over the metric names.
  static const std::vector<std::string> metrics = {"rms_tracking_error", "max_tracking_error", "reaching_time",
                                                   "chattering_index",   "control_energy",     "max_abs_input",
                                                   "max_abs_command",    "saturated_fraction"};
  expr::Tape cost;
  try {
    cost = expr::Tape::compile({expr::parse_expression(metric, metrics)}, static_cast<int>(metrics.size()));
  } catch (const std::exception& e) {
    throw std::invalid_argument("objective 'metric' (a metric or an expression over rms_tracking_error, "
                                "max_tracking_error, reaching_time, chattering_index, control_energy, "
                                "max_abs_input, max_abs_command, saturated_fraction): " + std::string(e.what()));
  }
  synthesis::TuningObjective obj;
  obj.kind = synthesis::TuningObjectiveKind::black_box;
  obj.description = "simulation cost " + metric;
  obj.black_box = [with_gains, cost](const Eigen::VectorXd& k) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    try {
      const nlohmann::json m = runtime::simulate_metrics(with_gains(k));
      if (m["diverged"].get<bool>()) return inf;
      std::vector<double> values;
      for (const auto& name : metrics)
        values.push_back(m[name].is_number() ? m[name].get<double>() : std::numeric_limits<double>::quiet_NaN());
      const double c = cost.evaluate(values)[0];
      return std::isfinite(c) ? c : inf;
    } catch (const std::exception&) {
      return inf;  // a gain the scenario rejects costs infinitely much
    }
  };
  return obj;
}

}  // namespace

TuneSpec tune_spec_from_json(const Json& spec, const std::string& dir) {
  require_known_keys(spec, {"problem", "gains", "objective", "search", "verify", "name", "description"}, "spec");
  for (const char* key : {"problem", "gains", "objective"})
    if (!spec.contains(key)) throw std::invalid_argument(std::string("missing key '") + key + "'");
  TuneSpec t;
  const Json& p = spec["problem"];
  t.problem = verify::problem_from_json(p.is_string() ? load_spec(p.get<std::string>().rfind("builtin:", 0) == 0
                                                              ? p.get<std::string>()
                                                              : resolve(p.get<std::string>(), dir))
                                              : p);
  if (!spec["gains"].is_object() || spec["gains"].empty())
    throw std::invalid_argument("'gains' must be an object of name: [lo, hi]");
  for (const auto& [name, range] : spec["gains"].items()) {
    const verify::VariableRange r = verify::read_range(name, range);
    if (is_empty(r.inner)) throw std::invalid_argument("gain '" + name + "': the range holds no double");
    t.gains.push_back({name, r.inner.lower(), r.inner.upper()});
  }
  make_gains_parameters(t.problem, t.gains);

  const Json& o = spec["objective"];
  if (!o.is_object() || !o.contains("kind")) throw std::invalid_argument("'objective' must be an object with a 'kind'");
  t.objective_kind = text(o["kind"], "objective 'kind'");
  if (t.objective_kind == "amplitude") {
    require_known_keys(o, {"kind", "expr"}, "objective");
    if (!o.contains("expr")) throw std::invalid_argument("the amplitude objective needs 'expr'");
    t.objective.kind = synthesis::TuningObjectiveKind::amplitude;
    t.objective.amplitude = text(o["expr"], "objective 'expr'");
    t.objective.description = "sup |" + t.objective.amplitude + "|";
  } else if (t.objective_kind == "simulation") {
    t.objective = simulation_objective(o, t.gains, dir);
  } else if (t.objective_kind == "certified-box") {
    require_known_keys(o, {"kind", "over", "tolerance"}, "objective");
    if (!o.contains("over") || !o["over"].is_array() || o["over"].empty())
      throw std::invalid_argument("the certified-box objective needs 'over': [parameter names]");
    t.objective.kind = synthesis::TuningObjectiveKind::certified_box;
    for (const auto& name : o["over"]) t.objective.paved.push_back(text(name, "'over' entry"));
    if (o.contains("tolerance")) {
      t.objective.pave_tolerance = number(o["tolerance"], "objective 'tolerance'");
      if (!(t.objective.pave_tolerance > 0)) throw std::invalid_argument("objective 'tolerance' must be > 0");
    }
    t.objective.description = "certified volume fraction";
  } else {
    throw std::invalid_argument("unknown objective kind '" + t.objective_kind +
                                "' (amplitude, simulation, certified-box)");
  }

  auto& s = t.options.search;
  if (spec.contains("search")) {
    const Json& so = spec["search"];
    require_known_keys(so, {"global", "local", "evaluations", "local_evaluations", "population", "seed", "rounds", "samples", "margin"},
               "search");
    if (so.contains("global")) {
      const auto m = synthesis::global_method_from_name(text(so["global"], "'global'"));
      if (!m) throw std::invalid_argument("unknown global method '" + so["global"].get<std::string>() +
                                          "' (GN_ISRES, GN_ESCH, GN_CRS2_LM, GN_DIRECT_L, DE)");
      s.global = *m;
    }
    if (so.contains("local")) {
      const auto m = synthesis::local_method_from_name(text(so["local"], "'local'"));
      if (!m) throw std::invalid_argument("unknown local method '" + so["local"].get<std::string>() +
                                          "' (auto, ipopt, LN_COBYLA, LD_SLSQP, none)");
      s.local = *m;
    }
    constexpr long kMaxEvaluations = 100'000'000;
    if (so.contains("evaluations"))
      s.global_evaluations = static_cast<int>(integer(so["evaluations"], "'evaluations'", 1, kMaxEvaluations));
    if (so.contains("local_evaluations"))
      s.local_evaluations = static_cast<int>(integer(so["local_evaluations"], "'local_evaluations'", 1, kMaxEvaluations));
    if (so.contains("population"))
      s.population = static_cast<unsigned>(integer(so["population"], "'population'", 0, 1'000'000));
    if (so.contains("seed"))
      s.seed = static_cast<std::uint64_t>(integer(so["seed"], "'seed'", 0, std::numeric_limits<long>::max()));
    if (so.contains("rounds")) t.options.rounds = static_cast<int>(integer(so["rounds"], "'rounds'", 0, 1000));
    // Ipopt's time per round grows fast with the samples (dense constraint Jacobian).
    if (so.contains("samples")) t.options.samples = static_cast<std::size_t>(integer(so["samples"], "'samples'", 0, 10'000));
    if (so.contains("margin")) {
      t.options.margin = number(so["margin"], "'margin'");
      if (t.options.margin < 0) throw std::invalid_argument("'margin' must be >= 0");
    }
  }
  const bool derivative_free = t.objective.kind != synthesis::TuningObjectiveKind::amplitude;
  if (derivative_free && (s.local == synthesis::LocalMethod::ipopt || s.local == synthesis::LocalMethod::slsqp))
    throw std::invalid_argument("local method " + synthesis::to_string(s.local) + " needs derivatives; the " +
                                t.objective_kind + " objective has none (use LN_COBYLA or none)");
  if (spec.contains("verify")) {
    const Json& v = spec["verify"];
    require_known_keys(v, {"max_boxes", "min_width"}, "verify");
    if (v.contains("max_boxes"))
      t.options.verify_boxes = static_cast<std::size_t>(integer(v["max_boxes"], "'max_boxes'", 1, 1'000'000'000));
    if (v.contains("min_width")) {
      t.options.min_width = number(v["min_width"], "'min_width'");
      if (!(t.options.min_width > 0)) throw std::invalid_argument("'min_width' must be > 0");
    }
  }
  return t;
}

Json load_tune_spec(const std::string& name_or_path, std::string& spec_dir) {
  const std::string prefix = "builtin:";
  if (name_or_path.rfind(prefix, 0) == 0) {
    const auto it = tune_specs().find(name_or_path.substr(prefix.size()));
    if (it == tune_specs().end())
      throw std::invalid_argument("unknown built-in tuning spec '" + name_or_path.substr(prefix.size()) +
                                  "' (known: " + builtin_tune_spec_names() + ")");
    spec_dir.clear();
    return it->second();
  }
  spec_dir = fs::path(name_or_path).parent_path().string();
  return read_json_file(name_or_path);
}

std::string builtin_tune_spec_names() {
  std::string names;
  for (const auto& [name, text] : tune_specs()) names += (names.empty() ? "" : ", ") + name;
  return names;
}

}  // namespace sliver::app
