// sliver synth lyap|care|dnn-riccati|place|robust-lyap SPEC.json [--json]
//
// Verified Lyapunov / Riccati solutions, the DNN-observer Riccati conditions of paper 001 and gains
// (docs/synthesis.md has the spec and output fields). Exit codes: 0 with an answer (a proved
// infeasible DNN Riccati condition is an answer); 1 when a well-formed CARE is proved to have no
// stabilizing solution; 2 for malformed input and for a Lyapunov equation proved to have no unique
// solution; 20 when neither the answer nor its negation could be proved ("status": "unknown").
#include <CLI/CLI.hpp>

#include <ctime>
#include <complex>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "numerics/json_decimal.hpp"
#include "numerics/json_input.hpp"
#include "app/subcommands.hpp"
#include "app/synth_robust_lyap.hpp"
#include "numerics/decimal.hpp"
#include "runtime/riccati_certificate.hpp"
#include "synthesis/dnn_observer.hpp"
#include "synthesis/gains.hpp"
#include "synthesis/lyapunov.hpp"
#include "synthesis/riccati.hpp"
#include "synthesis/undecided.hpp"
#include "synthesis/verified_matrix.hpp"

namespace sliver::app {
namespace {

constexpr int kExitNoStabilizingSolution = 1;
constexpr int kExitUnknown = 20;

struct SynthOptions {
  std::string spec;
  bool json = false;
  std::string certificate;  // --certificate FILE (lyap, care, dnn-riccati): the replayable certificate
};

// CPU seconds of the process since `start` (std::clock), the certificate's proof time: the solvers
// run on one thread, and CPU time is steadier than wall time on a shared machine.
double seconds_since(std::clock_t start) {
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

// Writes the certificate when one was asked for and the enclosures are verified; otherwise says why not.
void write_certificate_if(const std::string& path, bool verified, const std::function<Json()>& build) {
  if (path.empty()) return;
  if (!verified) {
    std::cerr << "sliver synth: no certificate written to " << path << ": the solution is not verified\n";
    return;
  }
  write_matrix_certificate(path, build());
}

Json read_spec(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  Json spec = parse_json_keeping_decimals(text.str());
  if (!spec.is_object()) throw std::invalid_argument(path + ": the spec must be a JSON object");
  return spec;
}

const Json& field(const Json& spec, const char* name) {
  if (!spec.contains(name)) throw std::invalid_argument(std::string("missing field \"") + name + "\"");
  return spec.at(name);
}

IntervalMatrix matrix_field(const Json& spec, const char* name) { return json_to_interval_matrix(field(spec, name), name); }

// A matrix, or a number s meaning s I (n x n).
IntervalMatrix square_field(const Json& spec, const char* name, Eigen::Index n) {
  const Json& v = field(spec, name);
  if (v.is_array()) return json_to_interval_matrix(v, name);
  IntervalMatrix m = IntervalMatrix::Constant(n, n, Interval(0.0));
  const Interval s = json_enclosure(v, name);
  for (Eigen::Index i = 0; i < n; ++i) m(i, i) = s;
  return m;
}

Interval scalar_field(const Json& spec, const char* name) { return json_enclosure(field(spec, name), name); }

double finite_midpoint(const Json& v, const std::string& what) {
  const Interval x = json_enclosure(v, what);
  if (is_empty(x) || !is_bounded(x)) throw std::invalid_argument(what + ": must be a finite number");
  return midpoint(x);
}

// A matrix for the float computations of `place`: finite entries, their midpoints.
Eigen::MatrixXd finite_matrix_field(const Json& spec, const char* name) {
  const IntervalMatrix m = matrix_field(spec, name);
  require_finite(m, name);
  return midpoint(m);
}

// A pole: a number or [re, im] (midpoints of the enclosures; placement is a float computation).
std::vector<std::complex<double>> poles_field(const Json& spec, const char* name) {
  const Json& v = field(spec, name);
  if (!v.is_array()) throw std::invalid_argument(std::string(name) + ": expected a list of poles");
  std::vector<std::complex<double>> poles;
  for (size_t k = 0; k < v.size(); ++k) {
    const std::string what = std::string(name) + "[" + std::to_string(k) + "]";
    const Json& p = v[k];
    if (p.is_array()) {
      if (p.size() != 2) throw std::invalid_argument(what + ": a complex pole is [re, im]");
      poles.emplace_back(finite_midpoint(p[0], what + "[0]"), finite_midpoint(p[1], what + "[1]"));
    } else {
      poles.emplace_back(finite_midpoint(p, what), 0.0);
    }
  }
  return poles;
}

LyapunovForm form_field(const Json& spec) {
  if (!spec.contains("form")) return LyapunovForm::AtP_PA;
  const Json& f = spec.at("form");
  const std::string s = f.is_string() ? json_decimal_string(f) : std::string();
  if (s == "AtP+PA" || s == "AtP_PA" || s == "A^TP+PA") return LyapunovForm::AtP_PA;
  if (s == "AP+PAt" || s == "AP_PAt" || s == "AP+PA^T") return LyapunovForm::AP_PAt;
  throw std::invalid_argument("form must be \"AtP+PA\" or \"AP+PAt\"");
}

// The keys every solution output shares.
void add_solution(Json& out, const char* name, const Eigen::MatrixXd& x, const IntervalMatrix& enclosure,
                  bool verified, double max_rel_width, Certainty pd, double residual) {
  out[name] = json_from_matrix(x);
  out["enclosure"] = json_from_interval_matrix(enclosure);
  out["verified"] = verified;
  out["max_rel_width"] = json_from_double(max_rel_width);
  out["positive_definite"] = to_string(pd);
  out["residual"] = json_from_double(residual);
}

std::string matrix_text(const Eigen::MatrixXd& m, const std::string& indent = "  ") {
  std::string s;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    s += indent + "[";
    for (Eigen::Index j = 0; j < m.cols(); ++j) s += (j ? ", " : "") + format_double(m(i, j));
    s += "]\n";
  }
  return s;
}

std::string solution_text(const char* name, const Eigen::MatrixXd& x, bool verified, double max_rel_width,
                          Certainty pd, double residual) {
  std::string s = std::string(name) + " =\n" + matrix_text(x);
  s += std::string("enclosure: ") + (verified ? "verified, max relative width " + format_double(max_rel_width)
                                              : "not verified") + "\n";
  s += std::string("positive definite: ") + to_string(pd) + "\n";
  s += "relative residual <= " + format_double(residual) + "\n";
  return s;
}

int run_lyap(const Json& spec, bool json, const std::string& certificate) {
  require_known_keys(spec, {"A", "Q", "form"}, "spec");
  const IntervalMatrix a = matrix_field(spec, "A");
  const IntervalMatrix q = matrix_field(spec, "Q");
  const LyapunovForm form = form_field(spec);
  const std::clock_t start = std::clock();
  const LyapunovResult r = solve_lyapunov(a, q, form);
  const double seconds = seconds_since(start);
  write_certificate_if(certificate, r.verified, [&] {
    return matrix_certificate("lyap", form == LyapunovForm::AtP_PA ? "AtP+PA" : "AP+PAt",
                              Json{{"A", certificate_data(spec.at("A"), "A")}, {"Q", certificate_data(spec.at("Q"), "Q")}},
                              {{"P", r.enclosure, r.positive_definite}}, seconds);
  });
  if (json) {
    Json out = Json::object();
    out["form"] = form == LyapunovForm::AtP_PA ? "AtP+PA" : "AP+PAt";
    add_solution(out, "P", r.P, r.enclosure, r.verified, r.max_rel_width, r.positive_definite, r.residual);
    std::cout << dump_json(out) << "\n";
  } else {
    std::cout << (form == LyapunovForm::AtP_PA ? "Lyapunov A^T P + P A + Q = 0\n" : "Lyapunov A P + P A^T + Q = 0\n")
              << solution_text("P", r.P, r.verified, r.max_rel_width, r.positive_definite, r.residual);
  }
  return kExitOk;
}

int run_care(const Json& spec, bool json, const std::string& certificate) {
  require_known_keys(spec, {"A", "B", "C", "Q", "R"}, "spec");
  if (spec.contains("B") && spec.contains("C"))
    throw std::invalid_argument("give \"B\" (LQR) or \"C\" (the dual LQE form), not both");
  const IntervalMatrix a = matrix_field(spec, "A");
  const IntervalMatrix q = matrix_field(spec, "Q");
  const IntervalMatrix r = matrix_field(spec, "R");
  const bool dual = !spec.contains("B") && spec.contains("C");
  CareResult c;
  Eigen::MatrixXd l;
  const std::clock_t start = std::clock();
  if (dual) {
    const LqeResult e = lqe_gain(a, matrix_field(spec, "C"), q, r);
    c = e.care;
    l = e.L;
  } else {
    c = solve_care(a, matrix_field(spec, "B"), q, r);
  }
  const double seconds = seconds_since(start);
  write_certificate_if(certificate, c.verified, [&] {
    const char* b = dual ? "C" : "B";
    Json data{{"A", certificate_data(spec.at("A"), "A")}, {b, certificate_data(spec.at(b), b)},
              {"Q", certificate_data(spec.at("Q"), "Q")}, {"R", certificate_data(spec.at("R"), "R")}};
    return matrix_certificate("care", dual ? "lqe" : "lqr", std::move(data),
                              {{"X", c.enclosure, c.positive_definite, c.stabilizing}}, seconds);
  });
  if (json) {
    Json out = Json::object();
    add_solution(out, "X", c.X, c.enclosure, c.verified, c.max_rel_width, c.positive_definite, c.residual);
    out["stabilizing"] = to_string(c.stabilizing);
    if (dual)
      out["L"] = json_from_matrix(l);
    else
      out["K"] = json_from_matrix(c.K);
    out["hamiltonian_margin"] = json_from_double(c.hamiltonian_margin);
    out["lyapunov_condition"] = json_from_double(c.lyapunov_condition);
    std::cout << dump_json(out) << "\n";
  } else {
    std::cout << (dual ? "Dual CARE (LQE) A X + X A^T - X C^T R^-1 C X + Q = 0\n"
                       : "CARE A^T X + X A - X B R^-1 B^T X + Q = 0\n")
              << solution_text("X", c.X, c.verified, c.max_rel_width, c.positive_definite, c.residual)
              << "stabilizing: " << to_string(c.stabilizing) << "\n"
              << (dual ? "L = X C^T R^-1 (observer A - L C) =\n" + matrix_text(l)
                       : "K = R^-1 B^T X (u = -K x) =\n" + matrix_text(c.K));
  }
  return kExitOk;
}

const char* feasibility(Certainty c) {
  return c == Certainty::proved ? "feasible" : c == Certainty::refuted ? "infeasible" : "unknown";
}

Json dnn_json(const DnnRiccatiResult& d) {
  Json out = Json::object();
  out["status"] = feasibility(d.feasible);
  // "feasible" is a decided answer; an unknown one leaves it out rather than read as false.
  if (d.feasible != Certainty::unknown) out["feasible"] = d.feasible == Certainty::proved;
  out["reason"] = d.reason;
  out["margin"] = json_from_double(d.margin);
  if (d.feasible == Certainty::proved) {
    add_solution(out, "P", d.P, d.enclosure, d.verified, d.max_rel_width, d.positive_definite, d.residual);
    out["stabilizing"] = to_string(d.stabilizing);
  }
  return out;
}

std::string dnn_text(const DnnRiccatiResult& d) {
  std::string s = std::string(feasibility(d.feasible)) + " (" + d.reason + ")\n";
  s += "margin (min |Re lambda| of the Hamiltonian): " + format_double(d.margin) + "\n";
  if (d.feasible == Certainty::proved)
    s += solution_text("P", d.P, d.verified, d.max_rel_width, d.positive_definite, d.residual);
  return s;
}

DnnObserverData observer_data(const Json& spec) {
  DnnObserverData d;
  d.A = matrix_field(spec, "A");
  const Eigen::Index n = d.A.rows();
  d.C = matrix_field(spec, "C");
  d.K1 = matrix_field(spec, "K1");
  d.W1 = matrix_field(spec, "W1");
  d.W2 = matrix_field(spec, "W2");
  const Eigen::Index p = d.C.rows();
  d.Lambda_sigma = square_field(spec, "Lambda_sigma", d.W1.cols());
  d.Lambda_phi = square_field(spec, "Lambda_phi", d.W2.cols());
  d.Lambda_f = square_field(spec, "Lambda_f", n);
  d.Lambda_xi1 = square_field(spec, "Lambda_xi1", n);
  d.Lambda_xi2 = square_field(spec, "Lambda_xi2", p);
  d.Lambda_1 = square_field(spec, "Lambda_1", n);
  d.Lambda_2 = square_field(spec, "Lambda_2", n);
  d.Lambda_fbar = square_field(spec, "Lambda_fbar", n);
  d.Lambda_ftilde = square_field(spec, "Lambda_ftilde", n);
  d.Lambda_K1 = square_field(spec, "Lambda_K1", n);
  d.Lambda_K2 = square_field(spec, "Lambda_K2", n);
  d.Lambda_u = square_field(spec, "Lambda_u", n);
  d.Q0 = square_field(spec, "Q0", n);
  d.delta = scalar_field(spec, "delta");
  d.f1 = scalar_field(spec, "f1");
  d.f2 = scalar_field(spec, "f2");
  d.l_sigma = scalar_field(spec, "l_sigma");
  d.phi_plus = scalar_field(spec, "phi_plus");
  d.v1 = scalar_field(spec, "v1");
  return d;
}

// A proved DNN condition: its enclosure, P > 0 and stabilizing proved, and A_j Hurwitz (implied by
// P > 0 with Q_j > 0, and for j = 2 a hypothesis proved before the solve).
MatrixCertificateEquation dnn_equation(const std::string& name, const DnnRiccatiResult& d) {
  return {name, d.enclosure, d.positive_definite, d.stabilizing, Certainty::proved};
}

int run_dnn_riccati(const Json& spec, bool json, const std::string& certificate) {
  if (spec.contains("R")) {
    require_known_keys(spec, {"A", "R", "Q"}, "spec");
    const std::clock_t start = std::clock();
    const DnnRiccatiResult d = solve_dnn_riccati(matrix_field(spec, "A"), matrix_field(spec, "R"), matrix_field(spec, "Q"));
    const double seconds = seconds_since(start);
    write_certificate_if(certificate, d.feasible == Certainty::proved, [&] {
      Json data{{"A", certificate_data(spec.at("A"), "A")}, {"R", certificate_data(spec.at("R"), "R")},
                {"Q", certificate_data(spec.at("Q"), "Q")}};
      return matrix_certificate("dnn-riccati", "direct", std::move(data), {dnn_equation("P", d)}, seconds);
    });
    if (json)
      std::cout << dump_json(dnn_json(d)) << "\n";
    else
      std::cout << "DNN Riccati P A + A^T P + P R P + Q = 0\n" << dnn_text(d);
    return d.feasible == Certainty::unknown ? kExitUnknown : kExitOk;
  }
  require_known_keys(spec,
                     {"A", "C", "K1", "W1", "W2", "Lambda_sigma", "Lambda_phi", "Lambda_f", "Lambda_xi1", "Lambda_xi2",
                      "Lambda_1", "Lambda_2", "Lambda_fbar", "Lambda_ftilde", "Lambda_K1", "Lambda_K2", "Lambda_u", "Q0",
                      "delta", "f1", "f2", "l_sigma", "phi_plus", "v1"},
                     "spec");
  const std::clock_t start = std::clock();
  const DnnObserverData observer = observer_data(spec);
  const auto data = dnn_riccati_data(observer);
  // R_j >= 0 and Q_j >= 0 hold by construction once dnn_riccati_data has proved the hypotheses.
  DnnRiccatiAssumptions assumed;
  assumed.q_positive_semidefinite = true;
  assumed.r_positive_semidefinite = true;
  DnnRiccatiResult results[2];
  for (int j = 0; j < 2; ++j) results[j] = solve_dnn_riccati(data[j].A, data[j].R, data[j].Q, {}, assumed);
  const double seconds = seconds_since(start);
  Certainty feasible = Certainty::proved;
  for (const auto& r : results)
    if (r.feasible == Certainty::refuted)
      feasible = Certainty::refuted;
    else if (r.feasible == Certainty::unknown && feasible == Certainty::proved)
      feasible = Certainty::unknown;
  std::string reason = feasible == Certainty::proved ? "both Riccati conditions (17) have proved positive definite solutions" : "";
  for (int j = 0; j < 2; ++j)
    if (results[j].feasible != Certainty::proved)
      reason += std::string(reason.empty() ? "" : "; ") + "j = " + std::to_string(j + 1) + " " +
                feasibility(results[j].feasible) + ": " + results[j].reason;
  write_certificate_if(certificate, feasible == Certainty::proved, [&] {
    // Every field as written; a number s for a square weight is s I.
    const Eigen::Index n = observer.A.rows(), p = observer.C.rows();
    const std::pair<const char*, Eigen::Index> fields[] = {
        {"A", 0}, {"C", 0}, {"K1", 0}, {"W1", 0}, {"W2", 0}, {"Lambda_sigma", observer.W1.cols()},
        {"Lambda_phi", observer.W2.cols()}, {"Lambda_f", n}, {"Lambda_xi1", n}, {"Lambda_xi2", p}, {"Lambda_1", n},
        {"Lambda_2", n}, {"Lambda_fbar", n}, {"Lambda_ftilde", n}, {"Lambda_K1", n}, {"Lambda_K2", n}, {"Lambda_u", n},
        {"Q0", n}, {"delta", 0}, {"f1", 0}, {"f2", 0}, {"l_sigma", 0}, {"phi_plus", 0}, {"v1", 0}};
    Json d = Json::object();
    for (const auto& [name, size] : fields) d[name] = certificate_data(spec.at(name), name, size);
    return matrix_certificate("dnn-riccati", "observer", std::move(d),
                              {dnn_equation("riccati_1", results[0]), dnn_equation("riccati_2", results[1])}, seconds);
  });
  if (json) {
    Json out = Json::object();
    out["status"] = feasibility(feasible);
    if (feasible != Certainty::unknown) out["feasible"] = feasible == Certainty::proved;
    out["reason"] = reason;
    for (int j = 0; j < 2; ++j) {
      Json eq = dnn_json(results[j]);
      eq["A"] = json_from_interval_matrix(data[j].A);
      eq["R"] = json_from_interval_matrix(data[j].R);
      eq["Q"] = json_from_interval_matrix(data[j].Q);
      out["riccati_" + std::to_string(j + 1)] = std::move(eq);
    }
    std::cout << dump_json(out) << "\n";
  } else {
    std::cout << "DNN observer Riccati conditions (paper 001, eq. 17): " << feasibility(feasible) << "\n";
    for (int j = 0; j < 2; ++j)
      std::cout << "j = " << j + 1 << ": P A_j + A_j^T P + P R_j P + Q_j = 0\n" << dnn_text(results[j]);
  }
  return feasible == Certainty::unknown ? kExitUnknown : kExitOk;
}

Json poles_json(const std::vector<std::complex<double>>& poles) {
  Json out = Json::array();
  for (const auto& p : poles)
    out.push_back(p.imag() == 0.0 ? json_from_double(p.real())
                                  : Json::array({json_from_double(p.real()), json_from_double(p.imag())}));
  return out;
}

int run_place(const Json& spec, bool json) {
  require_known_keys(spec, {"A", "B", "C", "poles", "observer_poles"}, "spec");
  NearestRounding nearest;
  const Eigen::MatrixXd a = finite_matrix_field(spec, "A");
  Json out = Json::object();
  std::string text;
  const bool has_b = spec.contains("B");
  const bool has_c = spec.contains("C");
  if (!has_b && !(has_c && spec.contains("observer_poles")))
    throw std::invalid_argument("missing field \"B\" (or \"C\" with \"observer_poles\")");
  if (!has_b && spec.contains("poles")) throw std::invalid_argument("\"poles\" needs \"B\"");
  if (has_b && !spec.contains("poles")) throw std::invalid_argument("missing field \"poles\"");
  if (spec.contains("observer_poles") && !has_c) throw std::invalid_argument("\"observer_poles\" needs \"C\"");
  Eigen::MatrixXd c;
  if (has_c) c = finite_matrix_field(spec, "C");
  if (has_b) {
    const Eigen::MatrixXd b = finite_matrix_field(spec, "B");
    const PlaceResult r = place_poles(a, b, poles_field(spec, "poles"));
    out["K"] = json_from_matrix(r.K);
    out["method"] = r.method;
    out["closed_loop_poles"] = poles_json(r.achieved);
    out["max_pole_error"] = json_from_double(r.max_pole_error);
    text += "K (u = -K x, " + r.method + ") =\n" + matrix_text(r.K) +
            "max |requested - achieved pole| = " + format_double(r.max_pole_error) + "\n";
    if (has_c && c.rows() == b.cols()) {
      const Eigen::MatrixXd s = static_feedforward(a, b, c, r.K);
      out["S"] = json_from_matrix(s);
      text += "S (u = S w - K x, y -> w) =\n" + matrix_text(s);
    }
  }
  if (has_c && spec.contains("observer_poles")) {
    const Eigen::MatrixXd l = place_observer(a, c, poles_field(spec, "observer_poles"));
    out["L"] = json_from_matrix(l);
    text += "L (observer error A - L C) =\n" + matrix_text(l);
  }
  if (json)
    std::cout << dump_json(out) << "\n";
  else
    std::cout << text;
  return kExitOk;
}

int run(const std::string& kind, const SynthOptions& o) {
  try {
    const Json spec = read_spec(o.spec);
    if (kind == "lyap") return run_lyap(spec, o.json, o.certificate);
    if (kind == "care") return run_care(spec, o.json, o.certificate);
    if (kind == "dnn-riccati") return run_dnn_riccati(spec, o.json, o.certificate);
    if (kind == "robust-lyap") return run_synth_robust_lyap(spec, o.json);
    return run_place(spec, o.json);
  } catch (const NoStabilizingSolution& e) {
    std::cerr << "sliver synth " << kind << ": " << e.what() << "\n";
    return kExitNoStabilizingSolution;
  } catch (const UndecidedAnswer& e) {
    if (o.json) {
      Json out = Json::object();
      out["status"] = "unknown";
      out["reason"] = e.what();
      std::cout << dump_json(out) << "\n";
    } else {
      std::cout << "unknown: " << e.what() << "\n";
    }
    return kExitUnknown;
  } catch (const std::exception& e) {
    std::cerr << "sliver synth " << kind << ": " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace

void add_synth_command(CLI::App& cli, Action& action) {
  CLI::App* synth = cli.add_subcommand("synth", "Verified Lyapunov/Riccati solutions and gains");
  synth->require_subcommand(1);
  const struct {
    const char* name;
    const char* help;
  } kinds[] = {
      {"lyap", "Lyapunov equation A^T P + P A + Q = 0 (or A P + P A^T + Q = 0) with a verified enclosure"},
      {"care", "CARE A^T X + X A - X B R^-1 B^T X + Q = 0: stabilizing solution, enclosure, K = R^-1 B^T X"},
      {"dnn-riccati", "DNN-observer Riccati condition P A + A^T P + P R P + Q = 0 (paper 001, eq. 17)"},
      {"place", "pole placement (u = -K x), feedforward S and observer gain L"},
      {"robust-lyap", "common P (and gain k or H_p) over a parameter box, proved at every vertex"},
  };
  for (const auto& k : kinds) {
    auto options = std::make_shared<SynthOptions>();
    CLI::App* sub = synth->add_subcommand(k.name, k.help);
    sub->add_option("spec", options->spec, "SPEC.json")->required();
    sub->add_flag("--json", options->json, "print the result as JSON");
    if (std::string(k.name) == "lyap" || std::string(k.name) == "care" || std::string(k.name) == "dnn-riccati")
      sub->add_option("--certificate", options->certificate,
                      "write the replayable certificate (checked by `sliver check FILE`) to FILE");
    const std::string name = k.name;
    sub->callback([&action, options, name]() { action = [options, name]() { return run(name, *options); }; });
  }
}

}  // namespace sliver::app
