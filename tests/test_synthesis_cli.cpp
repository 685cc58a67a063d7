// `sliver synth lyap|care|dnn-riccati|place SPEC.json [--json]`: exit codes (0 answer, 1 proved CARE
// non-existence, 2 bad input or proved non-unique Lyapunov, 20 unknown), JSON keys, outward
// enclosure of decimal inputs, one-line errors, badly scaled data, the DNN hypotheses.
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "cli_run.hpp"

namespace {

using Run = sliver_test::CliRun;

Run synth(const std::string& kind, const std::string& spec, bool json = true) {
  return sliver_test::run_sliver("synth " + kind + " '" + sliver_test::write_scratch_file(spec) + "'" +
                                 (json ? " --json" : ""));
}

bool one_line(const std::string& s) { return sliver_test::is_one_line(s); }

double bound(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>() == "inf" ? INFINITY : -INFINITY;
  return v.get<double>();
}

}  // namespace

TEST_CASE("synth lyap: keys, verified enclosure of decimal data") {
  const Run r = synth("lyap", R"({"A": [[-0.1, 1], [0, -0.3]], "Q": [[1, 0.1], [0.1, 2]], "form": "AtP+PA"})");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"P", "enclosure", "max_rel_width", "positive_definite", "residual", "verified"})
    REQUIRE(j.contains(key));
  REQUIRE(j["verified"] == true);
  REQUIRE(j["positive_definite"] == "proved");
  REQUIRE(j["max_rel_width"].get<double>() < 1e-12);
  REQUIRE(j["enclosure"].size() == 2);
  REQUIRE(j["enclosure"][0].size() == 2);
  // Scalar check of the decimal enclosure: a = -0.1, q = 1 gives p = 5 exactly, inside the bounds.
  const Run s = synth("lyap", R"({"A": [[-0.1]], "Q": [[1]]})");
  REQUIRE(s.code == 0);
  const auto e = nlohmann::json::parse(s.out)["enclosure"][0][0];
  REQUIRE(bound(e[0]) < 5.0);
  REQUIRE(bound(e[1]) > 5.0);
  // Human-readable output without --json.
  const Run h = synth("lyap", R"({"A": [[-2]], "Q": [[3]], "form": "AP+PAt"})", false);
  REQUIRE(h.code == 0);
  REQUIRE(h.out.find("P =") != std::string::npos);
  REQUIRE(h.out.find("positive definite: proved") != std::string::npos);
}

TEST_CASE("synth lyap: bad input and no unique solution exit 2 with one line") {
  for (const char* spec : {
           R"({"A": [[1, 0], [0, -1]], "Q": [[1, 0], [0, 1]]})",       // lambda_1 + lambda_2 = 0
           R"({"A": [[1, 0]], "Q": [[1]]})",                            // not square
           R"({"A": [[-1, 0], [0, -1]], "Q": [[1]]})",                  // mismatched sizes
           R"({"A": [[-1, 0], [0, -1]], "Q": [[1, 0.1], [0.2, 1]]})",   // Q not symmetric
           R"({"A": [["inf"]], "Q": [[1]]})",                           // non-finite
           R"({"A": [["nan"]], "Q": [[1]]})",                           // not a number
           R"({"A": [[-1]], "Q": [[1]], "form": "PA"})",                // unknown form
           R"({"A": [[-1]]})",                                          // missing Q
           R"({"A": [[-1]], )",                                         // malformed JSON
       }) {
    const Run r = synth("lyap", spec);
    INFO(spec);
    REQUIRE(r.code == 2);
    REQUIRE(one_line(r.err));
    REQUIRE(r.out.empty());
  }
  // Unstable A: solved, P reported not positive definite.
  const Run u = synth("lyap", R"({"A": [[1, 0], [0, 2]], "Q": [[1, 0], [0, 1]]})");
  REQUIRE(u.code == 0);
  REQUIRE(nlohmann::json::parse(u.out)["positive_definite"] == "refuted");
}

TEST_CASE("synth care: double integrator, K, and no stabilizing solution exits 1") {
  const Run r = synth("care", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"X", "enclosure", "max_rel_width", "positive_definite", "residual", "stabilizing", "K"})
    REQUIRE(j.contains(key));
  REQUIRE(j["stabilizing"] == "proved");
  REQUIRE(j["positive_definite"] == "proved");
  REQUIRE(bound(j["enclosure"][0][0][0]) <= std::sqrt(3.0));
  REQUIRE(bound(j["enclosure"][0][0][1]) >= std::sqrt(3.0));
  REQUIRE(j["K"][0][1].get<double>() == Approx(std::sqrt(3.0)));

  const Run bad = synth("care", R"({"A": [[1, 0], [0, -1]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1]]})");
  REQUIRE(bad.code == 1);
  REQUIRE(one_line(bad.err));
  REQUIRE(bad.err.find("not stabilizable") != std::string::npos);
  const Run axis = synth("care", R"({"A": [[0, 1], [-1, 0]], "B": [[0], [1]], "Q": [[0, 0], [0, 0]], "R": [[1]]})");
  REQUIRE(axis.code == 1);
  REQUIRE(axis.err.find("imaginary axis") != std::string::npos);
  const Run r_bad = synth("care", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[-1]]})");
  REQUIRE(r_bad.code == 2);
  REQUIRE(one_line(r_bad.err));
  // The dual (LQE) form: "C" instead of "B" gives the observer gain L.
  const Run lqe = synth("care", R"({"A": [[0, 1], [0, 0]], "C": [[1, 0]], "Q": [[1, 0], [0, 1]], "R": [[0.5]]})");
  REQUIRE(lqe.code == 0);
  REQUIRE(nlohmann::json::parse(lqe.out).contains("L"));
}

TEST_CASE("synth dnn-riccati: feasible, infeasible is an answer, observer data") {
  const Run f = synth("dnn-riccati", R"({"A": [[-1]], "R": [[0.5]], "Q": [[1.5]]})");
  REQUIRE(f.code == 0);
  const auto jf = nlohmann::json::parse(f.out);
  REQUIRE(jf["feasible"] == true);
  REQUIRE(jf["positive_definite"] == "proved");
  REQUIRE(jf.contains("reason"));
  REQUIRE(jf.contains("P"));
  const Run g = synth("dnn-riccati", R"({"A": [[-1]], "R": [[1]], "Q": [[2]]})");
  REQUIRE(g.code == 0);
  const auto jg = nlohmann::json::parse(g.out);
  REQUIRE(jg["feasible"] == false);
  REQUIRE(jg["status"] == "infeasible");
  REQUIRE(jg["reason"].get<std::string>().find("no symmetric solution") != std::string::npos);
  REQUIRE(jg.contains("margin"));
  const Run o = synth("dnn-riccati", R"({
    "A": [[-2, 1], [0, -3]], "C": [[1, 0]], "K1": [[0.5], [0.2]],
    "W1": [[0.1, 0], [0, 0.1]], "W2": [[0.2], [0.1]],
    "Lambda_sigma": 2, "Lambda_phi": [[4]], "Lambda_f": 10, "Lambda_xi1": 10, "Lambda_xi2": 5,
    "Lambda_1": 2, "Lambda_2": 2, "Lambda_fbar": [[0.1, 0], [0, 0.2]], "Lambda_ftilde": [[0.3, 0], [0, 0.1]],
    "Lambda_K1": 2, "Lambda_K2": 20, "Lambda_u": 0.1, "Q0": 1,
    "delta": 0.1, "f1": 0.5, "f2": 0.25, "l_sigma": 1, "phi_plus": 1, "v1": 0.5})");
  REQUIRE(o.code == 0);
  const auto jo = nlohmann::json::parse(o.out);
  REQUIRE(jo["feasible"] == true);
  REQUIRE(jo["riccati_1"]["feasible"] == true);
  REQUIRE(jo["riccati_2"]["positive_definite"] == "proved");
  REQUIRE(jo["riccati_1"].contains("R"));
  const Run bad = synth("dnn-riccati", R"({"A": [[-1]], "R": [[1]], "Q": [[-2]]})");
  REQUIRE(bad.code == 2);
}

TEST_CASE("synth place: K, S and L") {
  const Run r = synth("place", R"({"A": [[0, 1], [0, -1]], "B": [[0], [1]], "C": [[1, 0]],
                                   "poles": [[-2, 1], [-2, -1]], "observer_poles": [-5, -6]})");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["K"][0][0].get<double>() == Approx(5.0));  // s^2 + (1 + k2) s + k1 = s^2 + 4 s + 5
  REQUIRE(j["K"][0][1].get<double>() == Approx(3.0));
  REQUIRE(j["S"][0][0].get<double>() == Approx(5.0));
  REQUIRE(j.contains("L"));
  const Run bad = synth("place", R"({"A": [[0, 1], [0, 0]], "B": [[1], [0]], "poles": [-1, -2]})");
  REQUIRE(bad.code == 2);
  REQUIRE(one_line(bad.err));
  const Run unpaired = synth("place", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "poles": [[-1, 1], [-1, 2]]})");
  REQUIRE(unpaired.code == 2);
}

namespace {

// The observer-data spec of the test above with fields replaced (`patch`: a JSON object).
std::string observer_spec_patched(const std::string& patch) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "A": [[-2, 1], [0, -3]], "C": [[1, 0]], "K1": [[0.5], [0.2]],
    "W1": [[0.1, 0], [0, 0.1]], "W2": [[0.2], [0.1]],
    "Lambda_sigma": 2, "Lambda_phi": [[4]], "Lambda_f": 10, "Lambda_xi1": 10, "Lambda_xi2": 5,
    "Lambda_1": 2, "Lambda_2": 2, "Lambda_fbar": [[0.1, 0], [0, 0.2]], "Lambda_ftilde": [[0.3, 0], [0, 0.1]],
    "Lambda_K1": 2, "Lambda_K2": 20, "Lambda_u": 0.1, "Q0": 1,
    "delta": 0.1, "f1": 0.5, "f2": 0.25, "l_sigma": 1, "phi_plus": 1, "v1": 0.5})");
  j.merge_patch(nlohmann::json::parse(patch));
  return j.dump();
}

std::string observer_spec(const std::string& key, const std::string& value) {
  return observer_spec_patched("{\"" + key + "\": " + value + "}");
}

}  // namespace

TEST_CASE("synth: badly scaled well-posed problems are solved, not refused") {
  // Double integrator, Q = 1e12 I, R = 1: K = (sqrt(q), sqrt(q + 2 sqrt(q))) = (1e6, 1e6 + 1 - 5e-7).
  const Run q = synth("care", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1e12, 0], [0, 1e12]], "R": [[1]]})");
  REQUIRE(q.code == 0);
  const auto jq = nlohmann::json::parse(q.out);
  REQUIRE(jq["verified"] == true);
  REQUIRE(jq["stabilizing"] == "proved");
  REQUIRE(jq["positive_definite"] == "proved");
  REQUIRE(jq["K"][0][0].get<double>() == Approx(1e6).epsilon(1e-12));
  REQUIRE(jq["K"][0][1].get<double>() == Approx(std::sqrt(1e12 + 2e6)).epsilon(1e-12));
  // X(1, 1) = sqrt(q) sqrt(q + 2 sqrt(q)) lies in its enclosure.
  const double x11 = 1e6 * std::sqrt(1e12 + 2e6);
  REQUIRE(bound(jq["enclosure"][0][0][0]) <= x11 * (1 + 1e-15));
  REQUIRE(bound(jq["enclosure"][0][0][1]) >= x11 * (1 - 1e-15));
  // R = 1e-10: K = (1e5, sqrt(2e5 + 1e10)).
  const Run r = synth("care", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "Q": [[1, 0], [0, 1]], "R": [[1e-10]]})");
  REQUIRE(r.code == 0);
  const auto jr = nlohmann::json::parse(r.out);
  REQUIRE(jr["stabilizing"] == "proved");
  REQUIRE(jr["positive_definite"] == "proved");
  REQUIRE(jr["K"][0][0].get<double>() == Approx(1e5).epsilon(1e-12));
  REQUIRE(jr["K"][0][1].get<double>() == Approx(std::sqrt(1e10 + 2e5)).epsilon(1e-12));
  // A = -1e160 I: P = I / 2e160, no overflowing norm.
  const Run l = synth("lyap", R"({"A": [[-1e160, 0], [0, -1e160]], "Q": [[1, 0], [0, 1]]})");
  REQUIRE(l.code == 0);
  const auto jl = nlohmann::json::parse(l.out);
  REQUIRE(jl["verified"] == true);
  REQUIRE(jl["positive_definite"] == "proved");
  REQUIRE(jl["P"][0][0].get<double>() == Approx(5e-161).epsilon(1e-14));
  // dnn-riccati with A = -1e200: the Hamiltonian is far from the axis; p = 1e200 - sqrt(1e400 - 1) ~ 5e-201.
  const Run d = synth("dnn-riccati", R"({"A": [[-1e200]], "R": [[1]], "Q": [[1]]})");
  REQUIRE(d.code == 0);
  const auto jd = nlohmann::json::parse(d.out);
  REQUIRE(jd["status"] == "feasible");
  REQUIRE(jd["feasible"] == true);
  REQUIRE(jd["positive_definite"] == "proved");
  REQUIRE(jd["P"][0][0].get<double>() == Approx(5e-201).epsilon(1e-14));
  REQUIRE(jd["reason"].get<std::string>().find("imaginary") == std::string::npos);
}

TEST_CASE("synth: a suggested but unproved negative claim is unknown, exit 20") {
  // S diag(1, -1, -2) S^-1 (S = [[1, 1, 0], [0, 1, 1], [1, 0, 1]]): the eigenvalues 1 and -1 sum to 0,
  // but A is one dense block and nothing structural proves it.
  const char* a1 = R"({"A": [[0, -1, 1], [0.5, -1.5, -0.5], [1.5, -1.5, -0.5]], "Q": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})";
  const Run l = synth("lyap", a1);
  REQUIRE(l.code == 20);
  const auto jl = nlohmann::json::parse(l.out);
  REQUIRE(jl["status"] == "unknown");
  REQUIRE(jl["reason"].get<std::string>().find("neither proved nor refuted") != std::string::npos);
  REQUIRE(l.err.empty());
  // Without --json: one line on stdout.
  const Run t = synth("lyap", a1, false);
  REQUIRE(t.code == 20);
  REQUIRE(t.out.rfind("unknown: ", 0) == 0);
  // A solution beyond the double range (p = 1e300 / 2e-320) is no answer to print.
  const Run huge = synth("lyap", R"({"A": [[-1e-320]], "Q": [[1e300]]})");
  REQUIRE(huge.code == 20);
  REQUIRE(nlohmann::json::parse(huge.out)["reason"].get<std::string>().find("double range") != std::string::npos);
  // Decimal data: diag(0.1, -0.1) is an interval box whose members are not all singular.
  REQUIRE(synth("lyap", R"({"A": [[0.1, 0], [0, -0.1]], "Q": [[1, 0], [0, 1]]})").code == 20);
  // Exact doubles: diag(0.5, -0.5) and [[0, 1], [1, 0]] (trace exactly 0) are proved singular.
  const Run p = synth("lyap", R"({"A": [[0.5, 0], [0, -0.5]], "Q": [[1, 0], [0, 1]]})");
  REQUIRE(p.code == 2);
  REQUIRE(p.err.find("no unique solution") != std::string::npos);
  const Run sw = synth("lyap", R"({"A": [[0, 1], [1, 0]], "Q": [[1, 0], [0, 1]]})");
  REQUIRE(sw.code == 2);
  REQUIRE(sw.err.find("trace exactly 0") != std::string::npos);
  // CARE with Q = 0 and A = S [[0, 1, 0], [-1, 0, 0], [0, 0, -1]] S^-1 (eigenvalues +-i, -1, one dense
  // block): the Hamiltonian has +-i, but that is not proved, so no "no stabilizing solution".
  const Run c = synth("care", R"({"A": [[0, 1, -1], [0, 0, -1], [1, 0, -1]], "B": [[0], [0], [1]],
                                  "Q": [[0, 0, 0], [0, 0, 0], [0, 0, 0]], "R": [[1]]})");
  REQUIRE(c.code == 20);
  REQUIRE(nlohmann::json::parse(c.out)["status"] == "unknown");
  // The 2x2 A = [[1, 2], [-1, -1]] (trace exactly 0, det 1: +-i) with Q = 0 is proved.
  const Run c2 = synth("care", R"({"A": [[1, 2], [-1, -1]], "B": [[0], [1]], "Q": [[0, 0], [0, 0]], "R": [[1]]})");
  REQUIRE(c2.code == 1);
  REQUIRE(c2.err.find("imaginary axis") != std::string::npos);
  // DNN boundary case a = -1, r = q = 1: p = 1 solves it (not stabilizing), the Hamiltonian has a
  // double eigenvalue 0; neither feasibility nor infeasibility is proved.
  const Run d = synth("dnn-riccati", R"({"A": [[-1]], "R": [[1]], "Q": [[1]]})");
  REQUIRE(d.code == 20);
  const auto jd = nlohmann::json::parse(d.out);
  REQUIRE(jd["status"] == "unknown");
  REQUIRE_FALSE(jd.contains("feasible"));
  REQUIRE(jd.contains("reason"));
}

TEST_CASE("synth dnn-riccati: Theorem 1's hypotheses are proved before any verdict") {
  for (const auto& [key, value, name] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"Lambda_1", "-10", "Lambda_1"},
           {"Lambda_f", "-1", "Lambda_f"},
           {"Lambda_sigma", "[[1, 0], [0, -1]]", "Lambda_sigma"},
           {"Lambda_u", "0", "Lambda_u"},
           {"Lambda_fbar", "[[0.1, 0], [0, -0.2]]", "Lambda_fbar"},
           {"Lambda_K2", "[[1, 2], [2, 1]]", "Lambda_K2"},
           {"Q0", "-1", "Q0"},
           {"delta", "0", "delta"},
           {"f1", "-0.5", "f1"},
           {"v1", "-1", "v1"},
           {"A", "[[1, 0], [0, -3]]", "Hurwitz"},
           {"A", "[[0, 1], [-1, 0]]", "Hurwitz"},
       }) {
    INFO(key << " = " << value);
    const Run r = synth("dnn-riccati", observer_spec(key, value));
    REQUIRE(r.code == 2);
    REQUIRE(one_line(r.err));
    REQUIRE(r.err.find(name) != std::string::npos);
    REQUIRE(r.out.empty());
  }
  // A - K1 C not Hurwitz is an answer about Riccati condition 1: proved infeasible.
  const Run k = synth("dnn-riccati", observer_spec("K1", "[[-5], [0]]"));
  REQUIRE(k.code == 0);
  const auto jk = nlohmann::json::parse(k.out);
  REQUIRE(jk["status"] == "infeasible");
  REQUIRE(jk["riccati_1"]["status"] == "infeasible");
  REQUIRE(jk["riccati_1"]["reason"].get<std::string>().find("not Hurwitz") != std::string::npos);
  // Large nominal weights make R_1 = W1 Lsigma^-1 W1^T + ... ~ 1e4 I: the gain bound fails at
  // omega = 0 and the frequency witness proves condition 1 infeasible (R_1 >= 0 by construction).
  const Run w = synth("dnn-riccati", observer_spec_patched(R"({"W1": [[10, 0], [0, 10]], "Lambda_sigma": 0.01})"));
  const auto jw = nlohmann::json::parse(w.out);
  INFO(w.out);
  REQUIRE(w.code == 0);
  REQUIRE(jw["status"] == "infeasible");
  REQUIRE(jw["riccati_1"]["status"] == "infeasible");
  REQUIRE(jw["riccati_1"]["reason"].get<std::string>().find("no symmetric solution") != std::string::npos);
  // The direct form: Q must be proved positive definite, R positive semidefinite.
  REQUIRE(synth("dnn-riccati", R"({"A": [[-1]], "R": [[-1]], "Q": [[2]]})").code == 2);
  REQUIRE(synth("dnn-riccati", R"({"A": [[-1]], "R": [[1]], "Q": [[0]]})").code == 2);
}

TEST_CASE("synth: strict input (unknown keys, non-finite entries and poles)") {
  for (const auto& [kind, spec, name] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"lyap", R"({"A": [[-1]], "Q": [[1]], "from": "AtP+PA"})", "from"},
           {"care", R"({"A": [[-1]], "B": [[1]], "Q": [[1]], "R": [[1]], "S": [[0]]})", "S"},
           {"care", R"({"A": [[-1]], "B": [[1]], "C": [[1]], "Q": [[1]], "R": [[1]]})", "not both"},
           {"care", R"({"A": [[-1]], "B": [["inf"]], "Q": [[1]], "R": [[1]]})", "B"},
           {"dnn-riccati", R"({"A": [[-1]], "R": [[1]], "Q": [[2]], "Lambda_1": 2})", "Lambda_1"},
           {"dnn-riccati", R"({"A": [[-1]], "R": [["nan"]], "Q": [[2]]})", "R"},
           {"place", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "poles": [-1, -2], "gain": 1})", "gain"},
           {"place", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "poles": ["inf", -2]})", "poles[0]"},
           {"place", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "poles": [-1, "nan"]})", "poles[1]"},
           {"place", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "poles": [[-1, "inf"], [-1, "-inf"]]})", "poles[0][1]"},
           {"place", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "C": [[1, 0]], "poles": [-1, -2], "observer_poles": ["-inf", -3]})", "observer_poles[0]"},
           {"place", R"({"A": [[0, "inf"], [0, 0]], "B": [[0], [1]], "poles": [-1, -2]})", "A"},
           {"place", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]]})", "poles"},
           {"place", R"({"A": [[0, 1], [0, 0]], "B": [[0], [1]], "poles": [[0, 1e308], [0, -1e308]]})", "not finite"},
       }) {
    INFO(kind << " " << spec);
    const Run r = synth(kind, spec);
    REQUIRE(r.code == 2);
    REQUIRE(one_line(r.err));
    REQUIRE(r.err.find(name) != std::string::npos);
    REQUIRE(r.out.empty());
  }
}
