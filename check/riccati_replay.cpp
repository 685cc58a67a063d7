#include "check/riccati_replay.hpp"

#include <mpfr.h>

#include <ctime>
#include <cmath>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "check/riccati_interval_matrix.hpp"
#include "check/riccati_krawczyk.hpp"
#include "numerics/decimal.hpp"

namespace sliver::check {

namespace {

// A claim (or an input) that does not hold: the replay stops at the first one.
class ClaimFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void malformed(const std::string& what) { throw MalformedMatrixCertificate(what); }

const Json& member(const Json& object, const std::string& key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) malformed(where + ": missing field \"" + key + "\"");
  return object.at(key);
}

std::string as_string(const Json& v, const std::string& what) {
  if (!v.is_string()) malformed(what + ": expected a string");
  return v.get<std::string>();
}

double as_double(const Json& v, const std::string& what) {
  if (!v.is_number()) malformed(what + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) malformed(what + ": must be finite");
  return d;
}

Mpfi interval_of(double lo, double hi, const std::string& what) {
  if (!(lo <= hi)) malformed(what + ": lower bound above upper bound");
  Mpfi x(kRiccatiPrecision);
  mpfi_interv_d(x.get(), lo, hi);
  return x;
}

// A data entry: [text, lo, hi] (a number as written and its recorded enclosure) or [lo, hi].
Mpfi data_entry(const Json& e, const std::string& what) {
  if (!e.is_array() || (e.size() != 2 && e.size() != 3)) malformed(what + ": expected [text, lo, hi] or [lo, hi]");
  if (e.size() == 2) return interval_of(as_double(e[0], what), as_double(e[1], what), what);
  const std::string text = as_string(e[0], what);
  const double lo = as_double(e[1], what), hi = as_double(e[2], what);
  Mpfi recorded = interval_of(lo, hi, what);
  Mpfi exact(kRiccatiPrecision);
  try {
    enclose_text(exact.get(), text);
  } catch (const std::invalid_argument&) {
    malformed(what + ": \"" + text + "\" is not a number");
  }
  if (!inside(exact, recorded))
    throw ClaimFailed("data " + what + ": " + text + " is not inside its enclosure [" + format_double(lo) + ", " +
                      format_double(hi) + "]");
  return recorded;
}

struct DataMatrix {
  MpfiMatrix m;
  const Json* json = nullptr;
};

DataMatrix data_matrix(const Json& data, const std::string& name) {
  const Json& rows = member(data, name, "data");
  if (!rows.is_array() || rows.empty()) malformed("data " + name + ": expected a list of rows");
  const std::size_t r = rows.size();
  if (!rows[0].is_array() || rows[0].empty()) malformed("data " + name + ": expected a list of rows");
  const std::size_t c = rows[0].size();
  DataMatrix out{MpfiMatrix(r, c), &rows};
  for (std::size_t i = 0; i < r; ++i) {
    if (!rows[i].is_array() || rows[i].size() != c) malformed("data " + name + ": rows of different lengths");
    for (std::size_t j = 0; j < c; ++j)
      out.m(i, j) = data_entry(rows[i][j], name + "[" + std::to_string(i) + "][" + std::to_string(j) + "]");
  }
  return out;
}

void require_shape(const MpfiMatrix& m, std::size_t r, std::size_t c, const std::string& name) {
  if (m.rows() != r || m.cols() != c)
    malformed("data " + name + ": must be " + std::to_string(r) + "x" + std::to_string(c) + " (it is " +
              std::to_string(m.rows()) + "x" + std::to_string(m.cols()) + ")");
}

// Symmetric data: entry (i, j) written exactly as entry (j, i), so the claims are about the symmetric
// members of the intervals.
void require_symmetric(const DataMatrix& d, const std::string& name) {
  require_shape(d.m, d.m.rows(), d.m.rows(), name);
  const Json& rows = *d.json;
  for (std::size_t i = 0; i < d.m.rows(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (rows[i][j] != rows[j][i])
        throw ClaimFailed("data " + name + ": entries [" + std::to_string(i) + "][" + std::to_string(j) + "] and [" +
                          std::to_string(j) + "][" + std::to_string(i) + "] differ (it must be symmetric)");
}

MpfiMatrix inverse_or_fail(const MpfiMatrix& m, const std::string& name) {
  MpfiMatrix out;
  if (!inverse(m, out)) throw ClaimFailed("data " + name + ": could not be proved invertible");
  return out;
}

MpfiMatrix identity_times(const Mpfi& s, std::size_t n) {
  MpfiMatrix r(n, n);
  for (std::size_t i = 0; i < n; ++i) r(i, i) = s;
  return r;
}

Mpfi constant(unsigned long v) {
  Mpfi x(kRiccatiPrecision);
  mpfi_set_ui(x.get(), v);
  return x;
}

Mpfi times(const Mpfi& a, const Mpfi& b) {
  Mpfi r(kRiccatiPrecision);
  mpfi_mul(r.get(), a.get(), b.get());
  return r;
}

struct Equation {
  MpfiMatrix at, s, q;  // At^T P + P At + P S P + Q = 0 (s empty: S = 0)
};

enum class Claim { proved, refuted, unknown };

Claim claim_value(const Json& claims, const std::string& key, const std::string& where) {
  const std::string v = as_string(member(claims, key, where), where + " " + key);
  if (v == "proved") return Claim::proved;
  if (v == "refuted") return Claim::refuted;
  if (v == "unknown") return Claim::unknown;
  malformed(where + " " + key + ": expected \"proved\", \"refuted\" or \"unknown\"");
}

void require_known(const Json& object, const std::set<std::string>& keys, const std::string& where) {
  if (!object.is_object()) malformed(where + ": expected an object");
  for (auto it = object.begin(); it != object.end(); ++it)
    if (!keys.count(it.key())) malformed(where + ": unknown key \"" + it.key() + "\"");
}

// The DNN observer's two equations from its data, with the Theorem 1 hypotheses checked on request.
std::vector<Equation> observer_equations(const Json& data, bool check_hypotheses, std::size_t& confirmed) {
  const DataMatrix a = data_matrix(data, "A"), c = data_matrix(data, "C"), k1 = data_matrix(data, "K1"),
                   w1 = data_matrix(data, "W1"), w2 = data_matrix(data, "W2");
  const std::size_t n = a.m.rows(), p = c.m.rows();
  require_shape(a.m, n, n, "A");
  require_shape(c.m, p, n, "C");
  require_shape(k1.m, n, p, "K1");
  if (w1.m.rows() != n) malformed("data W1: must have " + std::to_string(n) + " rows");
  if (w2.m.rows() != n) malformed("data W2: must have " + std::to_string(n) + " rows");
  struct Named {
    const char* name;
    std::size_t size;
  };
  const Named lambda_names[] = {{"Lambda_sigma", w1.m.cols()}, {"Lambda_phi", w2.m.cols()}, {"Lambda_f", n},
                                {"Lambda_xi1", n},             {"Lambda_xi2", p},           {"Lambda_1", n},
                                {"Lambda_2", n},               {"Lambda_fbar", n},          {"Lambda_ftilde", n},
                                {"Lambda_K1", n},              {"Lambda_K2", n},            {"Lambda_u", n},
                                {"Q0", n}};
  std::vector<MpfiMatrix> l;
  for (const auto& nm : lambda_names) {
    DataMatrix d = data_matrix(data, nm.name);
    require_shape(d.m, nm.size, nm.size, nm.name);
    require_symmetric(d, nm.name);
    l.push_back(d.m);
  }
  const char* scalar_names[] = {"delta", "f1", "f2", "l_sigma", "phi_plus", "v1"};
  std::vector<Mpfi> sc;
  for (const char* nm : scalar_names) {
    const DataMatrix d = data_matrix(data, nm);
    require_shape(d.m, 1, 1, nm);
    sc.push_back(d.m(0, 0));
  }
  if (check_hypotheses) {
    if (!hurwitz(a.m)) throw ClaimFailed("hypotheses: A could not be proved Hurwitz");
    for (std::size_t i = 0; i < l.size(); ++i)
      if (!positive_definite_lower(l[i]))
        throw ClaimFailed(std::string("hypotheses: ") + lambda_names[i].name + " could not be proved positive definite");
    if (!strictly_positive(sc[0])) throw ClaimFailed("hypotheses: delta could not be proved positive");
    for (std::size_t i = 1; i < sc.size(); ++i)
      if (!nonnegative(sc[i])) throw ClaimFailed(std::string("hypotheses: ") + scalar_names[i] + " could not be proved nonnegative");
    ++confirmed;
  }
  const MpfiMatrix &ls = l[0], &lp = l[1], &lf = l[2], &lxi1 = l[3], &lxi2 = l[4], &l1 = l[5], &l2 = l[6], &lfbar = l[7],
                   &lftilde = l[8], &lk1 = l[9], &lk2 = l[10], &lu = l[11], &q0 = l[12];
  const Mpfi &delta = sc[0], &f1 = sc[1], &f2 = sc[2], &l_sigma = sc[3], &phi_plus = sc[4], &v1 = sc[5];
  Mpfi max_sigma(kRiccatiPrecision), max_fbar(kRiccatiPrecision), max_ftilde(kRiccatiPrecision);
  if (!lambda_max_enclosure(ls, max_sigma)) throw ClaimFailed("data Lambda_sigma: lambda_max could not be enclosed");
  if (!lambda_max_enclosure(lfbar, max_fbar)) throw ClaimFailed("data Lambda_fbar: lambda_max could not be enclosed");
  if (!lambda_max_enclosure(lftilde, max_ftilde)) throw ClaimFailed("data Lambda_ftilde: lambda_max could not be enclosed");
  const MpfiMatrix w1_term = multiply(multiply(w1.m, inverse_or_fail(ls, "Lambda_sigma")), transpose(w1.m));
  const MpfiMatrix w2_term = multiply(multiply(w2.m, inverse_or_fail(lp, "Lambda_phi")), transpose(w2.m));
  const MpfiMatrix inv_xi2 = inverse_or_fail(lxi2, "Lambda_xi2");
  const MpfiMatrix k1t = transpose(k1.m);
  const MpfiMatrix sigma_term = identity_times(times(max_sigma, l_sigma), n);
  const Mpfi delta2 = times(delta, delta);
  std::vector<Equation> eq(2);
  eq[0].at = subtract(a.m, multiply(k1.m, c.m));
  eq[0].s = add(add(add(w1_term, w2_term), add(inverse_or_fail(lf, "Lambda_f"), inverse_or_fail(lxi1, "Lambda_xi1"))),
                multiply(multiply(k1.m, inv_xi2), k1t));
  eq[0].q = add(add(add(scale(delta2, inverse_or_fail(l1, "Lambda_1")), scale(delta2, inverse_or_fail(l2, "Lambda_2"))),
                    add(scale(times(constant(2), f1), lfbar), sigma_term)),
                add(inverse_or_fail(lk1, "Lambda_K1"), q0));
  eq[1].at = a.m;
  const MpfiMatrix inner = add(multiply(multiply(c.m, lk1), transpose(c.m)), inv_xi2);
  eq[1].s = add(multiply(multiply(k1.m, inner), k1t), scale(constant(2), inverse_or_fail(lk2, "Lambda_K2")));
  Mpfi diag = times(times(constant(2), f1), max_fbar);
  const Mpfi f2_term = times(f2, max_ftilde);
  mpfi_add(diag.get(), diag.get(), f2_term.get());
  eq[1].q = add(add(identity_times(diag, n), scale(times(times(constant(2), phi_plus), v1), lu)),
                add(add(w1_term, w2_term), sigma_term));
  return eq;
}

std::vector<Equation> build_equations(const std::string& kind, const std::string& form, const Json& data,
                                      const Json& claims, std::size_t& confirmed) {
  std::vector<Equation> eqs;
  if (kind == "lyap") {
    if (form != "AtP+PA" && form != "AP+PAt") malformed("form: expected \"AtP+PA\" or \"AP+PAt\" for lyap");
    require_known(data, {"A", "Q"}, "data");
    const DataMatrix a = data_matrix(data, "A"), q = data_matrix(data, "Q");
    require_shape(a.m, a.m.rows(), a.m.rows(), "A");
    require_shape(q.m, a.m.rows(), a.m.rows(), "Q");
    require_symmetric(q, "Q");
    eqs.push_back({form == "AtP+PA" ? a.m : transpose(a.m), MpfiMatrix(), q.m});
  } else if (kind == "care") {
    if (form != "lqr" && form != "lqe") malformed("form: expected \"lqr\" or \"lqe\" for care");
    const bool lqr = form == "lqr";
    require_known(data, {"A", lqr ? "B" : "C", "Q", "R"}, "data");
    const DataMatrix a = data_matrix(data, "A"), b = data_matrix(data, lqr ? "B" : "C"), q = data_matrix(data, "Q"),
                     r = data_matrix(data, "R");
    const std::size_t n = a.m.rows();
    require_shape(a.m, n, n, "A");
    require_shape(q.m, n, n, "Q");
    require_symmetric(q, "Q");
    require_symmetric(r, "R");
    const std::size_t m = r.m.rows();
    if (lqr)
      require_shape(b.m, n, m, "B");
    else
      require_shape(b.m, m, n, "C");
    const MpfiMatrix rinv = inverse_or_fail(r.m, "R");
    Mpfi minus_one(kRiccatiPrecision);
    mpfi_set_si(minus_one.get(), -1);
    const MpfiMatrix g = lqr ? multiply(multiply(b.m, rinv), transpose(b.m)) : multiply(multiply(transpose(b.m), rinv), b.m);
    eqs.push_back({lqr ? a.m : transpose(a.m), scale(minus_one, g), q.m});
  } else if (kind == "dnn-riccati") {
    if (form == "direct") {
      require_known(data, {"A", "R", "Q"}, "data");
      const DataMatrix a = data_matrix(data, "A"), r = data_matrix(data, "R"), q = data_matrix(data, "Q");
      const std::size_t n = a.m.rows();
      require_shape(a.m, n, n, "A");
      require_shape(r.m, n, n, "R");
      require_shape(q.m, n, n, "Q");
      require_symmetric(r, "R");
      require_symmetric(q, "Q");
      eqs.push_back({a.m, r.m, q.m});
    } else if (form == "observer") {
      require_known(data,
                    {"A", "C", "K1", "W1", "W2", "Lambda_sigma", "Lambda_phi", "Lambda_f", "Lambda_xi1", "Lambda_xi2",
                     "Lambda_1", "Lambda_2", "Lambda_fbar", "Lambda_ftilde", "Lambda_K1", "Lambda_K2", "Lambda_u", "Q0",
                     "delta", "f1", "f2", "l_sigma", "phi_plus", "v1"},
                    "data");
      const Claim h = claim_value(claims, "hypotheses", "claims");
      if (h == Claim::refuted) throw ClaimFailed("hypotheses: a refuted hypothesis cannot be confirmed by this checker");
      eqs = observer_equations(data, h == Claim::proved, confirmed);
    } else {
      malformed("form: expected \"direct\" or \"observer\" for dnn-riccati");
    }
  } else {
    malformed("kind: expected \"lyap\", \"care\" or \"dnn-riccati\"");
  }
  return eqs;
}

MpfiMatrix solution_matrix(const Json& rows, std::size_t n, const std::string& name) {
  if (!rows.is_array() || rows.size() != n) malformed(name + " solution: expected " + std::to_string(n) + " rows");
  MpfiMatrix x(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!rows[i].is_array() || rows[i].size() != n) malformed(name + " solution: expected " + std::to_string(n) + " columns");
    for (std::size_t j = 0; j < n; ++j) {
      const std::string what = name + " solution[" + std::to_string(i) + "][" + std::to_string(j) + "]";
      const Json& e = rows[i][j];
      if (!e.is_array() || e.size() != 2) malformed(what + ": expected [lo, hi]");
      x(i, j) = interval_of(as_double(e[0], what), as_double(e[1], what), what);
    }
  }
  return x;
}

void check_equation(const Equation& eq, const Json& entry, const std::string& kind, std::size_t& confirmed) {
  const std::string name = as_string(member(entry, "name", "equation"), "equation name");
  const std::set<std::string> claim_keys = kind == "lyap"   ? std::set<std::string>{"symmetric_solution", "positive_definite"}
                                           : kind == "care" ? std::set<std::string>{"symmetric_solution", "positive_definite", "stabilizing"}
                                                            : std::set<std::string>{"symmetric_solution", "positive_definite",
                                                                                    "stabilizing", "a_hurwitz"};
  require_known(entry, {"name", "solution", "claims"}, "equation " + name);
  const Json& claims = member(entry, "claims", name);
  require_known(claims, claim_keys, name + " claims");
  const std::size_t n = eq.at.rows();
  const Json& rows = member(entry, "solution", name);
  const MpfiMatrix x = solution_matrix(rows, n, name);
  // Every equation's enclosure is the claim everything else rests on: it must be asserted.
  if (claim_value(claims, "symmetric_solution", name + " claims") != Claim::proved)
    malformed(name + " symmetric_solution: must be \"proved\" (nothing to replay otherwise)");
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (rows[i][j] != rows[j][i])
        throw ClaimFailed(name + " symmetric_solution: the enclosure is not symmetric at [" + std::to_string(i) + "][" +
                          std::to_string(j) + "]");
  std::string why;
  if (!krawczyk_symmetric_equation(eq.at, eq.s, eq.q, x, why)) throw ClaimFailed(name + " symmetric_solution: " + why);
  ++confirmed;
  switch (claim_value(claims, "positive_definite", name + " claims")) {
    case Claim::proved:
      if (!positive_definite_lower(x))
        throw ClaimFailed(name + " positive_definite: interval Cholesky of the enclosure fails");
      ++confirmed;
      break;
    case Claim::refuted:
      if (!not_positive_definite(x))
        throw ClaimFailed(name + " positive_definite (refuted): no vector with v^T P v <= 0 over the enclosure");
      ++confirmed;
      break;
    case Claim::unknown: break;
  }
  if (claim_keys.count("stabilizing")) {
    const Claim c = claim_value(claims, "stabilizing", name + " claims");
    if (c == Claim::refuted) throw ClaimFailed(name + " stabilizing: a refuted claim cannot be confirmed by this checker");
    if (c == Claim::proved) {
      MpfiMatrix closed = eq.at;
      if (eq.s.rows()) closed = add(eq.at, multiply(eq.s, x));
      if (!hurwitz(closed))
        throw ClaimFailed(name + " stabilizing: the closed-loop matrix could not be proved Hurwitz over the enclosure");
      ++confirmed;
    }
  }
  if (claim_keys.count("a_hurwitz")) {
    const Claim c = claim_value(claims, "a_hurwitz", name + " claims");
    if (c == Claim::refuted) throw ClaimFailed(name + " a_hurwitz: a refuted claim cannot be confirmed by this checker");
    if (c == Claim::proved) {
      if (!hurwitz(eq.at)) throw ClaimFailed(name + " a_hurwitz: the equation's A could not be proved Hurwitz");
      ++confirmed;
    }
  }
}

}  // namespace

bool is_matrix_certificate(const Json& document) {
  return document.is_object() && document.contains("format") && document.at("format") == kMatrixCertificateFormat;
}

MatrixReplayReport replay_matrix_certificate(const Json& c) {
  const std::clock_t start = std::clock();
  MatrixReplayReport r;
  if (!is_matrix_certificate(c)) malformed("not a sliver-matrix-certificate");
  require_known(c, {"format", "version", "kind", "form", "data", "claims", "equations", "proof_seconds"}, "certificate");
  const Json& version = member(c, "version", "certificate");
  if (!version.is_number_integer() || version.get<long long>() != 1) malformed("version: only version 1 is known");
  r.kind = as_string(member(c, "kind", "certificate"), "kind");
  const std::string form = as_string(member(c, "form", "certificate"), "form");
  r.proof_seconds = -1;
  if (c.contains("proof_seconds")) r.proof_seconds = as_double(c.at("proof_seconds"), "proof_seconds");
  const Json& data = member(c, "data", "certificate");
  const Json empty = Json::object();
  const Json& claims = c.contains("claims") ? c.at("claims") : empty;
  require_known(claims, {"hypotheses"}, "claims");
  const Json& equations = member(c, "equations", "certificate");
  if (!equations.is_array()) malformed("equations: expected a list");
  try {
    const std::vector<Equation> eqs = build_equations(r.kind, form, data, claims, r.claims_confirmed);
    if (equations.size() != eqs.size())
      malformed("equations: expected " + std::to_string(eqs.size()) + " (it has " + std::to_string(equations.size()) + ")");
    for (std::size_t k = 0; k < eqs.size(); ++k) check_equation(eqs[k], equations[k], r.kind, r.claims_confirmed);
    r.equations = eqs.size();
    r.confirmed = true;
  } catch (const ClaimFailed& e) {
    r.confirmed = false;
    r.failure = e.what();
  }
  r.seconds = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
  return r;
}

int check_matrix_certificate(const std::string& file, const Json& certificate, std::ostream& out, std::ostream& err) {
  MatrixReplayReport r;
  try {
    r = replay_matrix_certificate(certificate);
  } catch (const std::exception& e) {
    err << "sliver check: " << file << ": " << e.what() << "\n";
    return 2;
  }
  if (!r.confirmed) {
    err << "sliver check: rejected: " << r.failure << "\n";
    out << "certificate: rejected\n";
    return 1;
  }
  out << "certificate: confirmed (synth " << r.kind << ": " << r.equations << (r.equations == 1 ? " equation, " : " equations, ")
      << r.claims_confirmed << " claims confirmed)\n"
      << "replay seconds: " << format_double(r.seconds) << " (proof: "
      << (r.proof_seconds >= 0 ? format_double(r.proof_seconds) : std::string("not recorded")) << ")\n";
  return 0;
}

}  // namespace sliver::check
