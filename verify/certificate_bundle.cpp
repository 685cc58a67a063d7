#include "verify/certificate_bundle.hpp"

#include <stdexcept>

#include "numerics/json_decimal.hpp"
#include "verify/certificate_json.hpp"

namespace sliver::verify {

namespace {

Json ranges_json(const std::vector<std::array<std::string, 2>>& ranges) {
  Json out = Json::array();
  for (const auto& r : ranges) out.push_back(Json::array({r[0], r[1]}));
  return out;
}

}  // namespace

Json certificate_bundle_json(const CertificateBundle& b) {
  if (b.parameter_box.size() != b.paved.size())
    throw std::invalid_argument("certificate bundle: the parameter box needs one range per paved parameter");
  Json members = Json::array();
  for (const BundleMember& m : b.members) {
    if (m.box.size() != b.paved.size())
      throw std::invalid_argument("certificate bundle: a member box needs one range per paved parameter");
    Json positivity = m.positivity, decrease = m.decrease;
    positivity.erase("proof_seconds");
    decrease.erase("proof_seconds");
    members.push_back(Json{{"box", ranges_json(m.box)}, {"positivity", positivity}, {"decrease", decrease}});
  }
  const std::string text = members.dump();
  Json out;
  out["format"] = "sliver-certificate-bundle";
  out["version"] = kBundleVersion;
  out["kind"] = "lyapunov-gain-paving";
  out["description"] = b.description;
  out["paved"] = b.paved;
  out["parameter_box"] = ranges_json(b.parameter_box);
  out["claim"] = Json{{"members", b.members.size()}};
  out["members"] = Json{{"encoding", "zlib+base64"},
                        {"bytes", text.size()},
                        {"data", pack_bytes(std::vector<std::uint8_t>(text.begin(), text.end()))}};
  out["proof_seconds"] = json_from_double(b.seconds);
  return out;
}

}  // namespace sliver::verify
