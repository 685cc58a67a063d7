// Strict input through the command line: malformed JSON bytes, duplicate and unknown keys in every
// command's spec, and out-of-range option values each end in exit 2 with one line on stderr that
// names the problem, and nothing on stdout.
#include <catch2/catch.hpp>

#include <string>

#include "cli_run.hpp"

using namespace sliver_test;

namespace {

const std::string kVerifySpec = R"({"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["-x"], "V": "x^2")";
const std::string kScenario =
    R"({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1, 1]}, "Ts": 0.001, "horizon": 0.01)";
const std::string kTuneSpec = R"({"problem": {"states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]},
  "constants": {"a": 1}, "drift": ["-a*x"], "V": "x^2"}, "gains": {"a": [0.5, 2]},
  "objective": {"kind": "amplitude", "expr": "a*x"})";

// `sliver ARGS` fails with exit 2, one line on stderr containing every piece of `expected`.
void require_bad_input(const std::string& args, const std::vector<std::string>& expected) {
  const CliRun r = run_sliver(args);
  INFO("sliver " << args << "\nstderr: " << r.err);
  CHECK(r.code == 2);
  CHECK(is_one_line(r.err));
  CHECK(r.out.empty());
  for (const auto& piece : expected) CHECK(r.err.find(piece) != std::string::npos);
}

std::string file(const std::string& text) { return "'" + write_scratch_file(text) + "'"; }

}  // namespace

TEST_CASE("strict JSON: duplicate keys, NUL bytes, invalid UTF-8 and control escapes", "[cli][strict]") {
  const std::string dup_top = kVerifySpec + R"(, "V": "x^4"})";
  require_bad_input("verify " + file(dup_top), {"duplicate key 'V'"});
  const std::string dup_nested = R"({"states": {"x": [-1, 1], "x": [0, 1]}, "drift": ["-x"], "V": "x^2"})";
  require_bad_input("verify " + file(dup_nested), {"duplicate key 'x'", "'states'"});
  require_bad_input("pave " + file(dup_nested) + " --over x", {"duplicate key 'x'"});
  require_bad_input("verify " + file(kVerifySpec + "}" + std::string(1, '\0')), {"NUL byte", "line 1"});
  require_bad_input("verify " + file(R"({"states": {"x)" + std::string("\xff") + R"(": [-1, 1]}})"),
                    {"invalid UTF-8", "column 15"});
  // An overlong encoding of '/' and a lone surrogate half are not UTF-8 either.
  require_bad_input("verify " + file("{\"V\": \"\xc0\xaf\"}"), {"invalid UTF-8"});
  require_bad_input("verify " + file("{\"V\": \"\xed\xa0\x80\"}"), {"invalid UTF-8"});
  require_bad_input("verify " + file(R"({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "x\u0000^2"})"),
                    {"U+0000", "'V'"});
  require_bad_input("verify " + file(R"({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "\u001d1"})"),
                    {"U+001D", "'V'"});
  require_bad_input("tune " + file(kTuneSpec + R"(, "gains": {"a": [0, 1]}})"), {"duplicate key 'gains'"});
  require_bad_input("simulate " + file(kScenario + R"(, "Ts": 0.002})") + " --out " +
                        (cli_scratch_dir() / "dup").string(),
                    {"duplicate key 'Ts'"});
  require_bad_input("simulate " + file(kScenario + "}" + std::string(1, '\0')) + " --out " +
                        (cli_scratch_dir() / "nul").string(),
                    {"NUL byte"});
  require_bad_input("simulate " + file("{\"plant\": \"motor-rig\xfe\"}") + " --out " +
                        (cli_scratch_dir() / "utf").string(),
                    {"invalid UTF-8"});
}

TEST_CASE("strict JSON: a well-formed document with multi-byte UTF-8 still reads", "[cli][strict]") {
  const CliRun r = run_sliver("verify --quiet " + file(R"({"description": "Lyapunov: V(x) = x² ≥ 0 — ok 🙂",
    "states": {"x": [-1, 1]}, "exclude": {"x": [-0.1, 0.1]}, "drift": ["-x"], "V": "x^2"})"));
  INFO(r.err);
  CHECK(r.code == 0);
}

TEST_CASE("unknown keys are refused by every spec reader", "[cli][strict]") {
  require_bad_input("verify " + file(kVerifySpec + R"(, "bogus": 1})"), {"unknown key 'bogus'"});
  require_bad_input("pave " + file(kVerifySpec + R"(, "bogus": 1})") + " --over x", {"unknown key 'bogus'"});
  require_bad_input("tune " + file(kTuneSpec + R"(, "bogus": 1})"), {"unknown key 'bogus'"});
  require_bad_input("tune " + file(R"({"problem": "builtin:motor-rig", "gains": {"k1": [0.5, 2]},
    "objective": {"kind": "amplitude", "expr": "k1"}, "verify": {"max_boxes": 10, "depth": 3}})"),
                    {"unknown key 'depth'", "'verify'"});
  const std::string out = " --out " + (cli_scratch_dir() / "unknown").string();
  require_bad_input("simulate " + file(kScenario + R"(, "bogus": 1})") + out, {"unknown key 'bogus'", "scenario"});
  require_bad_input("simulate " + file(R"({"plant": {"name": "motor-rig", "mass": 2},
    "law": {"name": "state-feedback", "k": [1, 1]}, "Ts": 0.001, "horizon": 0.01})") + out,
                    {"unknown key 'mass'", "plant"});
  require_bad_input("simulate " + file(R"({"plant": "motor-rig",
    "law": {"name": "state-feedback", "k": [1, 1], "gain": 2}, "Ts": 0.001, "horizon": 0.01})") + out,
                    {"unknown key 'gain'", "law"});
}

TEST_CASE("values that make no sense in a spec are refused", "[cli][strict]") {
  require_bad_input("verify " + file(R"({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": ""})"), {"'V' is empty"});
  require_bad_input("verify " + file(R"({"states": {"x": [-1, 1]}, "drift": ["-x"], "V": "  "})"), {"'V' is empty"});
  require_bad_input("verify " + file(kVerifySpec + R"(, "q": ["inf"]})"), {"q[0]"});
  require_bad_input("verify " + file(kVerifySpec + R"(, "q": [-1]})"), {"q[0]"});
  require_bad_input("verify " + file(kVerifySpec + R"(, "min_width": 0})"), {"min_width"});
  // [1, 1 + 2^-52] holds no double strictly inside: the paver could never split it.
  const std::string narrow =
      R"({"states": {"x": [-1, 1]}, "params": {"a": [1, 1.0000000000000002]}, "drift": ["-a*x"], "V": "x^2"})";
  require_bad_input("pave " + file(narrow) + " --over a", {"'a'", "cannot be split"});
  require_bad_input("pave " + file(R"({"states": {"x": [-1, 1]}, "params": {"a": [2, 2]}, "drift": ["-a*x"], "V": "x^2"})") +
                        " --over a",
                    {"'a'", "cannot be split"});
}

TEST_CASE("simulate: tolerances and run length are bounded", "[cli][strict]") {
  const std::string out = " --out " + (cli_scratch_dir() / "bounds").string() + " --quiet --certify-boxes 0";
  const std::string base = R"({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1, 1]}, "integrator": "dopri5", )";
  require_bad_input("simulate " + file(base + R"("Ts": 0.001, "horizon": 0.01, "rel_tol": 1e-300})") + out, {"rel_tol"});
  require_bad_input("simulate " + file(base + R"("Ts": 0.001, "horizon": 0.01, "abs_tol": 0})") + out, {"abs_tol"});
  require_bad_input("simulate " + file(base + R"("Ts": 0.001, "horizon": 0.01, "rel_tol": 2})") + out, {"rel_tol"});
  require_bad_input("simulate " + file(base + R"("Ts": 1e-300, "horizon": 1})") + out, {"Ts", "1e15"});
  require_bad_input("simulate " + file(base + R"("Ts": 1e-300, "horizon": 1})") + out + " --allow-long", {"1e15"});
  // 2e8 samples: refused without --allow-long (the flag is not exercised here: it would run them).
  require_bad_input("simulate " + file(base + R"("Ts": 1e-8, "horizon": 2})") + out, {"Ts", "--allow-long"});
  require_bad_input("simulate " + file(base + R"("Ts": 1e-6, "horizon": 10, "substeps": 1000})") + out,
                    {"1e9 steps", "--allow-long"});
  require_bad_input("simulate " + file(R"({"plant": "motor-rig", "law": {"name": "state-feedback", "k": [1e999, 1]},
    "Ts": 0.001, "horizon": 0.01})") + out, {"number overflow", "1e999"});
}

TEST_CASE("numeric options are checked before anything runs", "[cli][strict]") {
  const std::string verify = "verify builtin:ito-scalar --quiet ";
  for (const char* bad : {"-1", "1025", "1.5", "x", "nan"}) require_bad_input(verify + "--threads " + bad, {"--threads"});
  for (const char* bad : {"0", "-5", "2e9", "1000000001", "inf", "18446744073709551615"})
    require_bad_input(verify + "--max-boxes " + bad, {"--max-boxes"});
  for (const char* bad : {"0", "-1e-3", "nan", "inf", "-inf", "1e999", "abc"})
    require_bad_input(verify + "--min-width " + bad, {"--min-width"});
  const std::string pave = "pave builtin:ito-scalar-pave --over p --quiet ";
  require_bad_input(pave + "--min-width 0", {"--min-width"});
  require_bad_input(pave + "--state-min-width nan", {"--state-min-width"});
  require_bad_input(pave + "--threads -3", {"--threads"});
  require_bad_input("tune builtin:ito-scalar-gain --quiet --threads -1", {"--threads"});
  require_bad_input("simulate " + file(kScenario + "}") + " --out " + (cli_scratch_dir() / "opt").string() +
                        " --certify-boxes -1",
                    {"--certify-boxes"});
  // The accepted forms still work.
  CHECK(run_sliver(verify + "--threads 1 --max-boxes 1000 --min-width 0.01").code == 0);
}
