// RegionContractor: no point of the region is ever removed (random points, checked in 256-bit MPFR),
// boxes outside the region are proved empty, and the projections cut where they should.
#include <catch2/catch.hpp>

#include <fstream>
#include <random>
#include <sstream>

#include "verify/region_contractor.hpp"
#include "verify_test_support.hpp"

using namespace sliver_test;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// 256-bit value of every constraint at the point: in the region when all are <= -1e-30 (the margin
// keeps points whose side of the boundary 256 bits could not settle out of the test) and the point
// is not strictly inside the exclude box.
bool in_region(const Loaded& l, const std::vector<double>& point) {
  MpfrPrecision precision(256);
  std::vector<MpfrFloat> in(point.begin(), point.end());
  for (const auto& tape : l.condition.constraints)
    if (!(tape.evaluate(in)[0] <= MpfrFloat(-1e-30))) return false;
  if (l.problem.exclude.empty()) return true;
  for (std::size_t i = 0; i < l.problem.states.size(); ++i) {
    const Interval& e = l.problem.exclude[i].outer;
    if (point[i] <= e.lower() || point[i] >= e.upper()) return true;
  }
  return false;
}

Loaded spec(const std::string& states, const std::string& exclude, const std::string& constraints) {
  return load(R"({"states": )" + states + (exclude.empty() ? "" : R"(, "exclude": )" + exclude) +
              R"(, "drift": [)" + std::string(states.find("y") != std::string::npos ? R"("-x", "-y")" : R"("-x")") +
              R"(], "V": "x^2", "constraints": )" + constraints + "}");
}

}  // namespace

TEST_CASE("region contraction never removes a point of the region (scaling family, MPFR points)") {
  std::vector<Loaded> problems;
  for (int n : {3, 5})
    problems.push_back(
        load(read_text(std::string(SLIVER_SOURCE_DIR) + "/bench/scaling/family_n" + std::to_string(n) + ".json")));
  // An off-centre ellipse with linear terms and a parameter in a product (all of degree 2).
  problems.push_back(load(R"({"states": {"x": [-2, 2], "y": [-2, 2]}, "params": {"p": [0, 1]},
      "drift": ["-x", "-y"], "V": "x^2",
      "constraints": ["(x - 0.3)^2 + 0.5*x*y + y^2 + 0.2*y + 0.1*p*x - 1"]})"));
  for (std::size_t which = 0; which < problems.size(); ++which) {
    const Loaded& l = problems[which];
    RegionContractor contractor(l.problem);
    REQUIRE(contractor.num_constraints() == 1);
    const Box root = initial_box(l.problem);
    std::mt19937_64 rng(45 + 2 * which);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::size_t emptied = 0, shrunk = 0, points_in_region = 0;
    UpwardRounding up;
    for (int trial = 0; trial < 400; ++trial) {
      // A random sub-box, from a tenth of the root's width down to a thousandth.
      Box box = root;
      const double scale = std::pow(10.0, -1.0 - 2.0 * unit(rng));
      for (auto& side : box) {
        const double w = width(side) * scale, lo = side.lower() + (width(side) - w) * unit(rng);
        side = Interval(lo, lo + w);
      }
      Box contracted = box;
      const bool nonempty = contractor.contract(contracted);
      if (!nonempty) ++emptied;
      else {
        for (std::size_t i = 0; i < box.size(); ++i) {
          REQUIRE(is_subset(contracted[i], box[i]));
          if (width(contracted[i]) < width(box[i])) ++shrunk;
        }
      }
      // Points near the corners too: they are where a cut would go wrong.
      for (int k = 0; k < 60; ++k) {
        std::vector<double> p(box.size());
        for (std::size_t i = 0; i < box.size(); ++i) {
          const double u = k % 3 == 0 ? std::round(unit(rng)) : unit(rng);
          p[i] = std::clamp(box[i].lower() + u * width(box[i]), box[i].lower(), box[i].upper());
        }
        if (!in_region(l, p)) continue;
        ++points_in_region;
        REQUIRE(nonempty);
        for (std::size_t i = 0; i < box.size(); ++i) REQUIRE(contains(contracted[i], p[i]));
      }
    }
    // The test says something: boxes were emptied and shrunk, and region points were checked.
    CHECK(emptied > 20);
    CHECK(shrunk > 5);
    CHECK(points_in_region > 1000);
  }
}

TEST_CASE("region contraction: the disc x^2 + y^2 <= 1 and the exclude box") {
  const Loaded l = spec(R"({"x": [-3, 3], "y": [-3, 3]})", R"({"x": [-0.5, 0.5], "y": [-0.5, 0.5]})",
                        R"(["x*x + y*y - 1"])");
  RegionContractor contractor(l.problem);
  UpwardRounding up;
  Box outside{Interval(1.0, 3.0), Interval(0.8, 3.0)};  // the corner x, y >= 0.8 misses the disc
  CHECK_FALSE(contractor.contract(outside));
  Box band{Interval(0.0, 3.0), Interval(0.0, 0.6)};
  REQUIRE(contractor.contract(band));
  CHECK(band[0].upper() >= 1.0);
  CHECK(band[0].upper() < 1.0 + 1e-12);  // x^2 <= 1 - y^2 <= 1
  // Inside the exclude box's y band, x must leave its interior: [0, 3] becomes [0.5, 1].
  Box strip{Interval(0.0, 3.0), Interval(-0.25, 0.25)};
  REQUIRE(contractor.contract(strip));
  CHECK(strip[0].lower() == 0.5);
  CHECK(strip[0].upper() < 1.0 + 1e-12);
  Box hole{Interval(-0.4, 0.4), Interval(-0.25, 0.25)};  // strictly inside the exclude box
  CHECK_FALSE(contractor.contract(hole));
  // The closed boundary stays in the region: a box touching it is kept.
  Box edge{Interval(0.5, 0.5), Interval(-0.25, 0.25)};
  CHECK(contractor.contract(edge));
}

TEST_CASE("region contraction: odd powers, exponentials, and constraints it leaves alone") {
  UpwardRounding up;
  {
    const Loaded l = spec(R"({"x": [-5, 5]})", "", R"(["x^3 - 8"])");
    RegionContractor c(l.problem);
    Box b{Interval(-5.0, 5.0)};
    REQUIRE(c.contract(b));
    CHECK(b[0].upper() >= 2.0);
    CHECK(b[0].upper() < 2.0 + 1e-12);
    CHECK(b[0].lower() == -5.0);
  }
  {
    const Loaded l = spec(R"({"x": [-5, 5]})", "", R"(["exp(x) - 2"])");
    RegionContractor c(l.problem);
    Box b{Interval(-5.0, 5.0)};
    REQUIRE(c.contract(b));
    CHECK(b[0].upper() >= std::log(2.0) - 1e-15);
    CHECK(b[0].upper() < std::log(2.0) + 1e-12);
    Box far{Interval(1.0, 5.0)};
    CHECK_FALSE(c.contract(far));
  }
  {
    // Not defined everywhere: left to the branch and bound's own test.
    const Loaded l = spec(R"({"x": [0.5, 5]})", "", R"(["log(x) - 1"])");
    RegionContractor c(l.problem);
    CHECK(c.num_constraints() == 0);
    Box b{Interval(3.0, 5.0)};
    CHECK(c.contract(b));
    CHECK(b[0].lower() == 3.0);
  }
}

TEST_CASE("region contraction keeps the verifier's answers, with fewer boxes") {
  const Loaded l = load(read_text(std::string(SLIVER_SOURCE_DIR) + "/bench/scaling/family_n3.json"));
  CertifyOptions off = quiet_options(1e-6), on = off, decide = off;
  off.contraction = RegionContraction::off;
  decide.contraction = RegionContraction::decide;
  off.threads = on.threads = decide.threads = 1;
  const CertifyResult a = certify_ito_condition(l.problem, l.condition, off);
  const CertifyResult b = certify_ito_condition(l.problem, l.condition, decide);
  const CertifyResult c = certify_ito_condition(l.problem, l.condition, on);
  REQUIRE(a.status == CertificateStatus::proved);
  REQUIRE(b.status == CertificateStatus::proved);
  REQUIRE(c.status == CertificateStatus::proved);
  const auto total = [](const CertifyResult& r) {
    return r.boxes.proved + r.boxes.discarded + r.boxes.undecided + r.boxes.refuted;
  };
  CHECK(total(b) <= total(a));
  CHECK(total(c) < total(a));
  // The same answer and counts on two threads.
  on.threads = 2;
  const CertifyResult d = certify_ito_condition(l.problem, l.condition, on);
  CHECK(total(d) == total(c));
  CHECK(d.boxes.proved == c.boxes.proved);
  CHECK(d.margin == c.margin);
}
