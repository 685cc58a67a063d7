// `sliver synth lyap|care|dnn-riccati|place SPEC.json [--json]`: exit codes (CONTRACTS 7), JSON keys,
// outward enclosure of decimal inputs, one-line errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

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
  REQUIRE(jg["reason"].get<std::string>().find("imaginary axis") != std::string::npos);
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
