// Matrix-equation certificates: written by `sliver synth lyap|care|dnn-riccati --certificate FILE`,
// replayed by the independent checker (check/riccati_replay) behind `sliver check`; tampered
// certificates are rejected naming the failing claim, malformed ones exit 2.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "check/riccati_interval_matrix.hpp"
#include "check/riccati_replay.hpp"
#include "cli_run.hpp"

namespace fs = std::filesystem;
using sliver::Json;
using sliver_test::read_text;
using sliver_test::run_sliver;
using sliver_test::write_scratch_file;

namespace {

// Runs `sliver synth KIND SPEC --certificate FILE` and returns the certificate.
Json synth_certificate(const std::string& kind, const std::string& spec_path) {
  const std::string cert = (sliver_test::cli_scratch_dir() / (kind + "_" + fs::path(spec_path).stem().string() + ".cert.json")).string();
  const auto r = run_sliver("synth " + kind + " '" + spec_path + "' --certificate '" + cert + "'");
  REQUIRE(r.code == 0);
  REQUIRE(fs::exists(cert));
  return Json::parse(read_text(cert));
}

sliver::check::MatrixReplayReport replay(const Json& c) { return sliver::check::replay_matrix_certificate(c); }

const std::string kCare = R"({"A": [[0, 1], [0.1, -0.3]], "B": [[0], [1]], "Q": [[1, 0.2], [0.2, 2]], "R": [[0.5]]})";

std::string repo_file(const std::string& rel) { return (fs::path(SLIVER_SOURCE_DIR) / rel).string(); }

sliver::check::Mpfi point(double v) {
  sliver::check::Mpfi x(sliver::check::kRiccatiPrecision);
  mpfi_set_d(x.get(), v);
  return x;
}

sliver::check::MpfiMatrix matrix2(double a, double b, double c, double d) {
  sliver::check::MpfiMatrix m(2, 2);
  m(0, 0) = point(a);
  m(0, 1) = point(b);
  m(1, 0) = point(c);
  m(1, 1) = point(d);
  return m;
}

}  // namespace

TEST_CASE("riccati certificate: the checker's interval tests decide small cases", "[riccati-certificate]") {
  using namespace sliver::check;
  CHECK(positive_definite_lower(matrix2(2, 1, 1, 2)));
  CHECK_FALSE(positive_definite_lower(matrix2(1, 2, 2, 1)));
  CHECK(not_positive_definite(matrix2(1, 2, 2, 1)));
  CHECK(hurwitz(matrix2(0, 1, -2, -3)));
  CHECK_FALSE(hurwitz(matrix2(0, 1, 2, -3)));
  Mpfi l(kRiccatiPrecision);
  REQUIRE(lambda_max_enclosure(matrix2(2, 0, 0, 5), l));
  CHECK(mpfi_is_inside_d(5.0, l.get()) > 0);
  CHECK(mpfi_is_inside_d(5.0 + 1e-9, l.get()) == 0);
  MpfiMatrix inv;
  REQUIRE(inverse(matrix2(2, 1, 1, 2), inv));
  Mpfi three_times(kRiccatiPrecision);  // 3 inv(0, 0) encloses 3 (2/3) = 2 exactly
  mpfi_mul_ui(three_times.get(), inv(0, 0).get(), 3);
  CHECK(mpfi_is_inside_ui(2, three_times.get()) > 0);
}

TEST_CASE("riccati certificate: synth care certificate replays, tampering is rejected", "[riccati-certificate]") {
  const std::string spec = write_scratch_file(kCare);
  const Json c = synth_certificate("care", spec);
  CHECK(c["format"] == "sliver-matrix-certificate");
  CHECK(c["version"] == 1);
  // The decimal as written, with its enclosure (1/10 is not a double).
  const Json& e = c["data"]["A"][1][0];
  CHECK(e[0] == "0.1");
  CHECK(e[1].get<double>() < e[2].get<double>());
  const auto ok = replay(c);
  CHECK(ok.confirmed);
  CHECK(ok.claims_confirmed == 3);
  CHECK(ok.proof_seconds > 0);
  // Through the CLI.
  const std::string path = write_scratch_file(c.dump());
  const auto r = run_sliver("check '" + path + "'");
  CHECK(r.code == 0);
  CHECK(r.out.find("certificate: confirmed (synth care") != std::string::npos);

  SECTION("an enclosure shrunk so that it misses the solution") {
    Json t = c;
    Json& x = t["equations"][0]["solution"][0][0];
    const double hi = x[1].get<double>();
    x[0] = hi - (hi - x[0].get<double>()) / 1024;  // the upper 1/1024th of the entry: the solution is below
    const auto v = replay(t);
    CHECK_FALSE(v.confirmed);
    CHECK(v.failure.find("X symmetric_solution") != std::string::npos);
  }
  SECTION("a matrix entry changed") {
    Json t = c;
    t["data"]["A"][1][1] = Json::array({"-0.31", -0.31000000000000005, -0.30999999999999994});
    const auto v = replay(t);
    CHECK_FALSE(v.confirmed);
    CHECK(v.failure.find("symmetric_solution") != std::string::npos);
  }
  SECTION("the decimal input replaced by its double") {
    Json t = c;
    t["data"]["A"][1][0] = Json::array({"0.1", 0.1, 0.1});
    const auto v = replay(t);
    CHECK_FALSE(v.confirmed);
    CHECK(v.failure.find("data A[1][0]: 0.1 is not inside its enclosure") != std::string::npos);
  }
  SECTION("a claim flipped") {
    Json t = c;
    t["equations"][0]["claims"]["positive_definite"] = "refuted";
    const auto v = replay(t);
    CHECK_FALSE(v.confirmed);
    CHECK(v.failure.find("X positive_definite") != std::string::npos);
  }
  SECTION("asymmetric data or enclosure") {
    Json t = c;
    t["data"]["Q"][0][1] = Json::array({"0.25", 0.25, 0.25});
    CHECK(replay(t).failure.find("data Q: entries [1][0] and [0][1] differ") != std::string::npos);
    Json u = c;
    u["equations"][0]["solution"][1][0] = u["equations"][0]["solution"][1][1];
    CHECK(replay(u).failure.find("X symmetric_solution: the enclosure is not symmetric") != std::string::npos);
  }
  SECTION("rejected through the CLI: exit 1, the claim named on one line") {
    Json t = c;
    t["equations"][0]["claims"]["positive_definite"] = "refuted";
    const auto v = run_sliver("check '" + write_scratch_file(t.dump()) + "'");
    CHECK(v.code == 1);
    CHECK(v.out == "certificate: rejected\n");
    CHECK(sliver_test::is_one_line(v.err));
    CHECK(v.err.find("X positive_definite") != std::string::npos);
  }
  SECTION("malformed: exit 2") {
    Json t = c;
    t["version"] = 2;
    CHECK(run_sliver("check '" + write_scratch_file(t.dump()) + "'").code == 2);
    Json u = c;
    u["equations"][0].erase("solution");
    const auto v = run_sliver("check '" + write_scratch_file(u.dump()) + "'");
    CHECK(v.code == 2);
    CHECK(v.err.find("solution") != std::string::npos);
    Json w = c;
    w["equations"][0]["claims"]["stabilizing"] = "yes";
    CHECK(run_sliver("check '" + write_scratch_file(w.dump()) + "'").code == 2);
  }
}

TEST_CASE("riccati certificate: the DNN observer's two conditions replay, tampering is rejected", "[riccati-certificate]") {
  // The reproduction's observer-data spec: the checker derives R_j, Q_j itself.
  const Json c = synth_certificate("dnn-riccati", repo_file("docs/reproduce/dnn-furuta/certificate_riccati.json"));
  CHECK(c["form"] == "observer");
  REQUIRE(c["equations"].size() == 2);
  const auto ok = replay(c);
  CHECK(ok.confirmed);
  CHECK(ok.equations == 2);
  CHECK(ok.claims_confirmed == 9);  // hypotheses + 4 per equation

  SECTION("a weight changed") {
    Json t = c;
    Json& w = t["data"]["Lambda_f"][0][0];
    w = Json::array({"3", 3, 3});
    const auto v = replay(t);
    CHECK_FALSE(v.confirmed);
    CHECK(v.failure.find("riccati_1 symmetric_solution") != std::string::npos);
  }
  SECTION("the second enclosure shrunk") {
    Json t = c;
    Json& x = t["equations"][1]["solution"][0][0];
    x[1] = x[0];
    const auto v = replay(t);
    CHECK_FALSE(v.confirmed);
    CHECK(v.failure.find("riccati_2") != std::string::npos);
  }
  SECTION("a hypothesis broken") {
    Json t = c;
    t["data"]["delta"][0][0] = Json::array({"-0.5", -0.5, -0.5});
    const auto v = replay(t);
    CHECK_FALSE(v.confirmed);
    CHECK(v.failure == "hypotheses: delta could not be proved positive");
  }
}

TEST_CASE("riccati certificate: lyap certificates and a refuted P > 0", "[riccati-certificate]") {
  // Q indefinite: P solves the equation but is not positive definite.
  const Json c = synth_certificate("lyap", write_scratch_file(R"({"A": [[0, 1], [-2, -3]], "Q": [[1, 0], [0, -1]]})"));
  CHECK(c["equations"][0]["claims"]["positive_definite"] == "refuted");
  CHECK(replay(c).confirmed);
  Json t = c;
  t["equations"][0]["claims"]["positive_definite"] = "proved";
  const auto v = replay(t);
  CHECK_FALSE(v.confirmed);
  CHECK(v.failure == "P positive_definite: interval Cholesky of the enclosure fails");
  // The other form.
  const Json d = synth_certificate("lyap", write_scratch_file(R"({"A": [[-1, 0.3], [0, -2]], "Q": [[2, 0], [0, 1]], "form": "AP+PAt"})"));
  CHECK(replay(d).confirmed);
}

TEST_CASE("riccati certificate: no certificate for an unproved answer", "[riccati-certificate]") {
  // P A + A^T P + P R P + Q = 0 with A = -1, R = 1, Q = 2 has no solution (proved infeasible).
  const std::string spec = write_scratch_file(R"({"A": [[-1]], "R": [[1]], "Q": [[2]]})");
  const std::string cert = (sliver_test::cli_scratch_dir() / "infeasible.cert.json").string();
  const auto r = run_sliver("synth dnn-riccati '" + spec + "' --certificate '" + cert + "'");
  CHECK(r.code == 0);
  CHECK_FALSE(fs::exists(cert));
  CHECK(r.err.find("no certificate written") != std::string::npos);
}

TEST_CASE("riccati certificate: the anti-stabilizing solution is not confirmed stabilizing", "[riccati-certificate]") {
  // 2x - x^2 + 1 = 0 (A = B = Q = R = 1): x = 1 + sqrt 2 is the stabilizing solution, 1 - sqrt 2 the other.
  const Json c = synth_certificate("care", write_scratch_file(R"({"A": [[1]], "B": [[1]], "Q": [[1]], "R": [[1]]})"));
  REQUIRE(replay(c).confirmed);
  Json t = c;
  t["equations"][0]["solution"] = Json::array({Json::array({Json::array({-0.4142135623731, -0.4142135623730})})});
  t["equations"][0]["claims"]["positive_definite"] = "refuted";
  const auto v = replay(t);
  CHECK_FALSE(v.confirmed);
  CHECK(v.failure.find("X stabilizing: the closed-loop matrix could not be proved Hurwitz") != std::string::npos);
  // The same enclosure without the stabilizing claim: a solution, not positive definite.
  t["equations"][0]["claims"]["stabilizing"] = "unknown";
  CHECK(replay(t).confirmed);
}

TEST_CASE("riccati certificate: dnn-riccati with R and Q given directly", "[riccati-certificate]") {
  const Json c = synth_certificate(
      "dnn-riccati", write_scratch_file(R"({"A": [[-1, 0.5], [0, -2]], "R": [[1, 0], [0, 0.5]], "Q": [[0.5, 0.1], [0.1, 0.3]]})"));
  CHECK(c["form"] == "direct");
  const auto ok = replay(c);
  CHECK(ok.confirmed);
  CHECK(ok.claims_confirmed == 4);
  Json t = c;
  t["data"]["R"][0][0] = Json::array({"2", 2, 2});  // P R P grows: the enclosure no longer solves it
  CHECK(replay(t).failure.find("P symmetric_solution") != std::string::npos);
}
