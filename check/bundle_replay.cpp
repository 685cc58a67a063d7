#include "check/bundle_replay.hpp"

#include <chrono>
#include <map>
#include <vector>

#include "check/certificate_fields.hpp"
#include "check/mpfi_evaluator.hpp"
#include "check/polynomial_form.hpp"
#include "numerics/expression.hpp"

namespace sliver::check {

namespace {

struct Rejected {
  std::string message;
};

constexpr unsigned long kPrecision = 128;

// A written bound with its enclosure, for exact order tests between written numbers.
struct Bound {
  std::string text;
  Mpfi enclosure{kPrecision};
};

Bound read_bound(const Json& j, const std::string& where) {
  Bound b;
  b.text = text_of(j, where);
  try {
    enclose_text(b.enclosure.get(), b.text);
  } catch (const std::invalid_argument& e) {
    malformed(where + ": " + e.what());
  }
  return b;
}

// a <= b, proved (the same text, or a's enclosure entirely below b's).
bool proved_le(const Bound& a, const Bound& b) {
  return a.text == b.text || mpfr_cmp(&a.enclosure.get()->right, &b.enclosure.get()->left) <= 0;
}

using Box = std::vector<std::pair<Bound, Bound>>;

Box read_box(const Json& j, std::size_t dims, const std::string& where) {
  if (!j.is_array() || j.size() != dims) malformed(where + ": expected one [lo, hi] per paved parameter");
  Box box;
  for (std::size_t i = 0; i < dims; ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    if (!j[i].is_array() || j[i].size() != 2) malformed(w + ": expected [lo, hi]");
    box.emplace_back(read_bound(j[i][0], w), read_bound(j[i][1], w));
    if (!proved_le(box.back().first, box.back().second)) malformed(w + ": inverted range");
  }
  return box;
}

std::string box_text(const std::vector<std::string>& names, const Box& box) {
  std::string out;
  for (std::size_t i = 0; i < box.size(); ++i)
    out += (i ? ", " : "") + names[i] + " [" + box[i].first.text + ", " + box[i].second.text + "]";
  return out;
}

double volume(const Box& box) {
  double v = 1;
  for (const auto& [lo, hi] : box) v *= mpfi_get_d(hi.enclosure.get()) - mpfi_get_d(lo.enclosure.get());
  return v;
}

// The written ranges of a certificate's problem entries ("states" or "params"), by name.
std::map<std::string, Json> ranges_by_name(const Json& problem, const char* key) {
  std::map<std::string, Json> out;
  if (!problem.contains(key)) return out;
  for (const Json& r : problem.at(key)) out[text_of(field(r, "name", key), key)] = field(r, "range", key);
  return out;
}

// (name, written range) of each state, in variable order.
std::vector<std::pair<std::string, Json>> states_in_order(const Json& problem) {
  std::vector<std::pair<std::string, Json>> out;
  for (const Json& r : field(problem, "states", "problem"))
    out.emplace_back(text_of(field(r, "name", "states"), "states.name"), field(r, "range", "states"));
  return out;
}

std::map<std::string, std::string> constant_values(const Json& problem) {
  std::map<std::string, std::string> out;
  if (!problem.contains("constants")) return out;
  for (const auto& [name, value] : problem.at("constants").items())
    out[name] = text_of(field(value, "value", "constants." + name), "constants." + name);
  return out;
}

bool empty_or_absent(const Json& problem, const char* key) {
  return !problem.contains(key) || (problem.at(key).is_array() && problem.at(key).empty());
}

// The positivity argument: W homogeneous of degree d and f = -x/d give grad W . f = -W (Euler), so
// F = -W + q|x| < 0 on the region means W > q|x| >= 0 there; the region holds the boundary of a box
// around 0 (the exclude box lies strictly inside it, which the replay checks), which every ray from 0
// meets, and W(t x) = t^d W(x) carries W > 0 to every x != 0. Throws Rejected naming what is missing.
void check_positivity_shape(const Json& cert) {
  const Json& p = field(cert, "problem", "positivity");
  if (!empty_or_absent(p, "params")) throw Rejected{"positivity: the problem has parameters"};
  if (!empty_or_absent(p, "diffusion")) throw Rejected{"positivity: the problem has a diffusion"};
  if (!empty_or_absent(p, "constraints")) throw Rejected{"positivity: the problem has constraints"};
  if (!p.contains("V")) throw Rejected{"positivity: W is not written as an expression V"};
  std::vector<std::string> names;
  const Json& states = field(p, "states", "positivity.problem");
  for (const Json& s : states) {
    names.push_back(text_of(field(s, "name", "states"), "states.name"));
    const Json& e = field(s, "enclosure", "states");
    Bound lo = read_bound(e.at(0), "states.enclosure"), hi = read_bound(e.at(1), "states.enclosure");
    if (!(mpfr_sgn(&lo.enclosure.get()->right) < 0 && mpfr_sgn(&hi.enclosure.get()->left) > 0))
      throw Rejected{"positivity: the range of '" + names.back() + "' does not have 0 inside"};
  }
  const std::size_t n = names.size();
  const std::map<std::string, std::string> constants = constant_values(p);
  auto parse = [&](const Json& j, const std::string& where) {
    try {
      return expr::parse_expression(text_of(j, where), names, constants);
    } catch (const std::exception& e) {
      malformed("positivity." + where + ": " + e.what());
    }
  };
  const PolynomialForm w(parse(p.at("V"), "V"), n, kPrecision);
  const std::optional<unsigned> degree = w.homogeneous_degree();
  if (!degree || *degree == 0) throw Rejected{"positivity: V is not a homogeneous polynomial in the states"};
  const Json& drift = field(p, "drift", "positivity.problem");
  if (!drift.is_array() || drift.size() != n) malformed("positivity.drift: expected one expression per state");
  for (std::size_t i = 0; i < n; ++i)
    if (!PolynomialForm(parse(drift[i], "drift"), n, kPrecision).is_variable_times(i, -1, *degree))
      throw Rejected{"positivity: drift[" + std::to_string(i) + "] is not -" + names[i] + "/" + std::to_string(*degree) +
                     " (V has degree " + std::to_string(*degree) + ")"};
  if (p.contains("q"))
    for (const Json& q : p.at("q")) {
      const Bound lo = read_bound(field(q, "enclosure", "q").at(0), "q.enclosure");
      if (mpfr_sgn(&lo.enclosure.get()->left) < 0) throw Rejected{"positivity: a rate q is negative"};
    }
}

// Both certificates are about the same W on the same region of the same states.
void check_same_function(const Json& positivity, const Json& decrease) {
  const Json& p = field(positivity, "problem", "positivity");
  const Json& d = field(decrease, "problem", "decrease");
  if (!d.contains("V") || d.at("V") != p.at("V")) throw Rejected{"the decrease certificate's V is not the positivity's"};
  const auto pc = constant_values(p), dc = constant_values(d);
  for (const auto& [name, value] : pc) {
    const auto it = dc.find(name);
    if (it == dc.end() || it->second != value)
      throw Rejected{"constant '" + name + "' differs between the positivity and decrease certificates"};
  }
  if (states_in_order(p) != states_in_order(d)) throw Rejected{"the two certificates have different states or state ranges"};
  const Json none = Json::array();
  if ((p.contains("exclude") ? p.at("exclude") : none) != (d.contains("exclude") ? d.at("exclude") : none))
    throw Rejected{"the two certificates have different exclude boxes"};
  // A constraint would prove the decrease on part of the region only, a diffusion another claim.
  if (!empty_or_absent(d, "constraints")) throw Rejected{"decrease: the problem has constraints"};
  if (!empty_or_absent(d, "diffusion")) throw Rejected{"decrease: the problem has a diffusion"};
}

// Replays one member certificate; it must be a confirmed verify certificate with status proved.
ReplayReport replay_proved(const Json& cert, const char* role, const ReplayOptions& options) {
  const ReplayReport r = replay_certificate(cert, options);
  if (!r.confirmed) throw Rejected{std::string(role) + ": " + r.failure};
  if (r.command != "verify" || r.status != "proved")
    throw Rejected{std::string(role) + ": the certificate's status is " + r.status + ", not proved"};
  return r;
}

}  // namespace

bool is_certificate_bundle(const Json& document) {
  return document.is_object() && document.contains("format") && document.at("format") == "sliver-certificate-bundle";
}

BundleReport replay_bundle(const Json& bundle, const ReplayOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (!is_certificate_bundle(bundle)) malformed("not a sliver certificate bundle (format)");
  const Json& version = field(bundle, "version", "bundle");
  if (!version.is_number_integer() || version.get<long>() != 1)
    malformed("unsupported bundle version (this checker reads version 1)");
  BundleReport rep;
  rep.kind = text_of(field(bundle, "kind", "bundle"), "kind");
  if (rep.kind != "lyapunov-gain-paving") malformed("kind: '" + rep.kind + "' is not a bundle kind this checker reads");
  if (bundle.contains("proof_seconds") && bundle.at("proof_seconds").is_number())
    rep.proof_seconds = bundle.at("proof_seconds").get<double>();
  std::vector<std::string> paved;
  const Json& paved_json = field(bundle, "paved", "bundle");
  if (!paved_json.is_array() || paved_json.empty()) malformed("paved: expected parameter names");
  for (const Json& name : paved_json) paved.push_back(text_of(name, "paved"));
  const Box whole = read_box(field(bundle, "parameter_box", "bundle"), paved.size(), "parameter_box");
  const Json& claimed = field(field(bundle, "claim", "bundle"), "members", "claim");
  if (!claimed.is_number_unsigned()) malformed("claim.members: expected a count");
  const Json& packed = field(bundle, "members", "bundle");
  if (text_of(field(packed, "encoding", "members"), "members.encoding") != "zlib+base64")
    malformed("members.encoding: expected zlib+base64");
  const Json& bytes = field(packed, "bytes", "members");
  if (!bytes.is_number_unsigned()) malformed("members.bytes: expected a count");
  const std::vector<std::uint8_t> text =
      decode_packed(text_of(field(packed, "data", "members"), "members.data"), bytes.get<std::size_t>(), "members");
  Json members;
  try {
    members = Json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    malformed(std::string("members: not JSON: ") + e.what());
  }
  if (!members.is_array()) malformed("members: expected an array");
  std::vector<Box> boxes;
  for (std::size_t k = 0; k < members.size(); ++k)
    boxes.push_back(read_box(field(members[k], "box", "member " + std::to_string(k)), paved.size(),
                             "member " + std::to_string(k) + ".box"));
  try {
    if (claimed.get<std::size_t>() != members.size())
      throw Rejected{"claim: " + std::to_string(claimed.get<std::size_t>()) + " members, the bundle holds " +
                     std::to_string(members.size())};
    double covered = 0;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const std::string label = "member " + std::to_string(k) + " (" + box_text(paved, boxes[k]) + ")";
      try {
        for (std::size_t i = 0; i < paved.size(); ++i)
          if (!proved_le(whole[i].first, boxes[k][i].first) || !proved_le(boxes[k][i].second, whole[i].second))
            throw Rejected{"its box is not inside the paved box"};
        for (std::size_t j = 0; j < k; ++j) {
          bool apart = false;
          for (std::size_t i = 0; i < paved.size() && !apart; ++i)
            apart = proved_le(boxes[k][i].second, boxes[j][i].first) || proved_le(boxes[j][i].second, boxes[k][i].first);
          if (!apart) throw Rejected{"its box overlaps member " + std::to_string(j) + "'s"};
        }
        const Json& positivity = field(members[k], "positivity", label);
        const Json& decrease = field(members[k], "decrease", label);
        check_positivity_shape(positivity);
        check_same_function(positivity, decrease);
        const auto params = ranges_by_name(field(decrease, "problem", "decrease"), "params");
        for (std::size_t i = 0; i < paved.size(); ++i) {
          const auto it = params.find(paved[i]);
          if (it == params.end()) throw Rejected{"decrease: '" + paved[i] + "' is not a parameter"};
          if (it->second != Json::array({boxes[k][i].first.text, boxes[k][i].second.text}))
            throw Rejected{"decrease: the range of '" + paved[i] + "' is not the member's box"};
        }
        for (const ReplayReport& r : {replay_proved(positivity, "positivity", options), replay_proved(decrease, "decrease", options)}) {
          rep.leaves += r.leaves;
          rep.checker_boxes += r.checker_boxes;
          ++rep.certificates;
        }
      } catch (const Rejected& r) {
        throw Rejected{label + ": " + r.message};
      } catch (const MalformedCertificate& e) {
        malformed(label + ": " + e.what());
      }
      covered += volume(boxes[k]);
    }
    rep.members = members.size();
    rep.covered_fraction = covered / volume(whole);
    rep.confirmed = true;
  } catch (const Rejected& r) {
    rep.failure = r.message;
  } catch (const nlohmann::json::exception& e) {
    malformed(e.what());
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

}  // namespace sliver::check
