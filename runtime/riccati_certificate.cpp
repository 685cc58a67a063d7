#include "runtime/riccati_certificate.hpp"

#include <algorithm>
#include <stdexcept>

#include "numerics/json_decimal.hpp"
#include "runtime/output_set.hpp"

namespace sliver {

namespace {

Json entry(const Json& v, const std::string& what) {
  const Interval x = json_enclosure(v, what);
  if (is_empty(x) || !is_bounded(x)) throw std::invalid_argument(what + ": must be a finite number");
  return Json::array({decimal_text(v, what), json_from_double(x.lower()), json_from_double(x.upper())});
}

}  // namespace

Json certificate_data(const Json& given, const std::string& what, Eigen::Index identity_size) {
  Json rows = Json::array();
  if (!given.is_array()) {
    const Eigen::Index n = identity_size > 0 ? identity_size : 1;
    for (Eigen::Index i = 0; i < n; ++i) {
      Json row = Json::array();
      for (Eigen::Index j = 0; j < n; ++j) row.push_back(i == j ? entry(given, what) : Json::array({"0", 0, 0}));
      rows.push_back(std::move(row));
    }
    return rows;
  }
  for (std::size_t i = 0; i < given.size(); ++i) {
    Json row = Json::array();
    const Json& r = given[i];
    if (!r.is_array()) {
      row.push_back(entry(r, what + "[" + std::to_string(i) + "]"));
    } else {
      for (std::size_t j = 0; j < r.size(); ++j)
        row.push_back(entry(r[j], what + "[" + std::to_string(i) + "][" + std::to_string(j) + "]"));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

Json certificate_data(const IntervalMatrix& m) { return json_from_interval_matrix(m); }

Json certificate_data(const DnnObserverData& d) {
  const auto scalar = [](const Interval& x) { return Json::array({Json::array({json_from_interval(x)})}); };
  Json data = Json::object();
  data["A"] = certificate_data(d.A);
  data["C"] = certificate_data(d.C);
  data["K1"] = certificate_data(d.K1);
  data["W1"] = certificate_data(d.W1);
  data["W2"] = certificate_data(d.W2);
  data["Lambda_sigma"] = certificate_data(d.Lambda_sigma);
  data["Lambda_phi"] = certificate_data(d.Lambda_phi);
  data["Lambda_f"] = certificate_data(d.Lambda_f);
  data["Lambda_xi1"] = certificate_data(d.Lambda_xi1);
  data["Lambda_xi2"] = certificate_data(d.Lambda_xi2);
  data["Lambda_1"] = certificate_data(d.Lambda_1);
  data["Lambda_2"] = certificate_data(d.Lambda_2);
  data["Lambda_fbar"] = certificate_data(d.Lambda_fbar);
  data["Lambda_ftilde"] = certificate_data(d.Lambda_ftilde);
  data["Lambda_K1"] = certificate_data(d.Lambda_K1);
  data["Lambda_K2"] = certificate_data(d.Lambda_K2);
  data["Lambda_u"] = certificate_data(d.Lambda_u);
  data["Q0"] = certificate_data(d.Q0);
  data["delta"] = scalar(d.delta);
  data["f1"] = scalar(d.f1);
  data["f2"] = scalar(d.f2);
  data["l_sigma"] = scalar(d.l_sigma);
  data["phi_plus"] = scalar(d.phi_plus);
  data["v1"] = scalar(d.v1);
  return data;
}

Json matrix_certificate(const std::string& kind, const std::string& form, Json data,
                        const std::vector<MatrixCertificateEquation>& equations, double proof_seconds) {
  Json c = Json::object();
  c["format"] = "sliver-matrix-certificate";
  c["version"] = 1;
  c["kind"] = kind;
  c["form"] = form;
  c["data"] = std::move(data);
  // The observer form's R_j, Q_j exist only under Theorem 1's hypotheses, which the solver proved
  // before it built them.
  if (kind == "dnn-riccati" && form == "observer") c["claims"] = Json{{"hypotheses", "proved"}};
  Json eqs = Json::array();
  for (const auto& e : equations) {
    Json claims = Json::object();
    claims["symmetric_solution"] = "proved";
    claims["positive_definite"] = to_string(e.positive_definite);
    if (kind != "lyap") claims["stabilizing"] = to_string(e.stabilizing);
    if (kind == "dnn-riccati") claims["a_hurwitz"] = to_string(e.a_hurwitz);
    // The solution is symmetric, so it lies in X and in X^T: the certificate states their
    // intersection, a symmetric enclosure.
    IntervalMatrix x = e.enclosure;
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      for (Eigen::Index j = 0; j < i; ++j) {
        const double lo = std::max(x(i, j).lower(), x(j, i).lower()), hi = std::min(x(i, j).upper(), x(j, i).upper());
        if (!(lo <= hi)) throw std::runtime_error(e.name + ": the enclosure holds no symmetric matrix");
        x(i, j) = x(j, i) = Interval(lo, hi);
      }
    eqs.push_back(Json{{"name", e.name}, {"solution", certificate_data(x)}, {"claims", std::move(claims)}});
  }
  c["equations"] = std::move(eqs);
  if (proof_seconds >= 0) c["proof_seconds"] = json_from_double(proof_seconds);
  return c;
}

void write_matrix_certificate(const std::string& path, const Json& certificate) {
  runtime::write_file_atomic(path, dump_json(certificate) + "\n");
}

}  // namespace sliver
