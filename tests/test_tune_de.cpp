// `sliver tune --algorithm de`: differential evolution (pagmo2 DE/rand/1/bin) as the global search of
// the certified tuning; the answer is certified, reports its method, does not depend on the verifier's
// thread count, and an unknown algorithm is a one-line input error.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"

TEST_CASE("tune --algorithm de certifies the Itô threshold", "[tune-cli]") {
  const auto r = sliver_test::run_sliver("tune builtin:ito-scalar-gain --algorithm de --json --quiet --threads 1");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["certified"] == true);
  CHECK(j["search"]["global"] == "DE");
  const double a = j["gains"]["a"].get<double>();
  CHECK(a > 0.72);
  CHECK(a < 0.7201);
  const auto again = sliver_test::run_sliver("tune builtin:ito-scalar-gain --algorithm de --json --quiet --threads 2");
  REQUIRE(again.code == 0);
  CHECK(nlohmann::json::parse(again.out)["gains"] == j["gains"]);
}

TEST_CASE("tune --algorithm rejects unknown names", "[tune-cli]") {
  const auto r = sliver_test::run_sliver("tune builtin:ito-scalar-gain --algorithm simplex --quiet");
  CHECK(r.code == 2);
  CHECK(sliver_test::is_one_line(r.err));
  CHECK(r.err.find("--algorithm") != std::string::npos);
}
