#include "verify/certificate_json.hpp"

#include <zlib.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <unistd.h>

#include "numerics/decimal.hpp"
#include "numerics/expression.hpp"
#include "numerics/json_decimal.hpp"

namespace sliver::verify {

namespace {

// A double exactly, as a C99 hex float ("0x1.999999999999ap-4").
Json hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return Json(std::string(buf));
}

Json hex_pair(double lo, double hi) { return Json::array({hex(lo), hex(hi)}); }

Json written_range(const Json& value, const std::string& what) {
  if (!value.is_array() || value.size() != 2) throw std::invalid_argument(what + ": expected [lo, hi]");
  return Json::array({decimal_text(value[0], what + " lower bound"), decimal_text(value[1], what + " upper bound")});
}

Json ranges(const Json& spec_object, const std::vector<VariableRange>& ranges, const std::string& key) {
  Json out = Json::array();
  for (const auto& r : ranges) {
    Json item = Json::object();
    item["name"] = r.name;
    item["range"] = written_range(spec_object.at(r.name), key + "." + r.name);
    item["enclosure"] = hex_pair(r.outer.lower(), r.outer.upper());
    out.push_back(item);
  }
  return out;
}

Json number_item(const std::string& text) {
  const Interval e = enclose_decimal(text);
  return Json{{"value", text}, {"enclosure", hex_pair(e.lower(), e.upper())}};
}

const char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

}  // namespace

std::string pack_bytes(const std::vector<std::uint8_t>& bytes) {
  uLongf size = compressBound(static_cast<uLong>(bytes.size()));
  std::vector<Bytef> z(size);
  if (compress2(z.data(), &size, bytes.data(), static_cast<uLong>(bytes.size()), 9) != Z_OK)
    throw std::runtime_error("certificate: zlib compression failed");
  z.resize(size);
  std::string out;
  for (std::size_t i = 0; i < z.size(); i += 3) {
    const std::uint32_t b0 = z[i], b1 = i + 1 < z.size() ? z[i + 1] : 0, b2 = i + 2 < z.size() ? z[i + 2] : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += i + 1 < z.size() ? kBase64[(v >> 6) & 63] : '=';
    out += i + 2 < z.size() ? kBase64[v & 63] : '=';
  }
  return out;
}

std::vector<std::uint8_t> unpack_bytes(const std::string& text) {
  std::vector<std::uint8_t> z;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const char* p = std::strchr(kBase64, c);
    if (c == '\0' || !p) throw std::invalid_argument("certificate: bad base64 data");
    acc = (acc << 6) | static_cast<std::uint32_t>(p - kBase64);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      z.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  std::vector<std::uint8_t> out(std::max<std::size_t>(64, z.size() * 8));
  for (;;) {
    uLongf size = static_cast<uLongf>(out.size());
    const int rc = uncompress(out.data(), &size, z.data(), static_cast<uLong>(z.size()));
    if (rc == Z_OK) {
      out.resize(size);
      return out;
    }
    if (rc != Z_BUF_ERROR || out.size() > (std::size_t{1} << 32)) throw std::invalid_argument("certificate: bad zlib data");
    out.resize(out.size() * 4);
  }
}

Json certificate_json(const Json& spec, const ItoProblem& problem, const CertificateTree& tree,
                      const CertificateInfo& info) {
  Json p = Json::object();
  p["states"] = ranges(spec.at("states"), problem.states, "states");
  if (!problem.params.empty()) p["params"] = ranges(spec.at("params"), problem.params, "params");
  if (!problem.exclude.empty()) {
    Json ex = Json::array();
    for (std::size_t i = 0; i < problem.states.size(); ++i) {
      const std::string& name = problem.states[i].name;
      Json item = Json::object();
      item["name"] = name;
      item["range"] = written_range(spec.at("exclude").at(name), "exclude." + name);
      item["interior"] = hex_pair(problem.exclude[i].interior.lower(), problem.exclude[i].interior.upper());
      ex.push_back(item);
    }
    p["exclude"] = ex;
  }
  if (!problem.constants.empty()) {
    Json c = Json::object();
    for (const auto& [name, text] : problem.constants) c[name] = number_item(text);
    p["constants"] = c;
  }
  p["drift"] = problem.drift;
  if (!problem.diffusion.empty()) p["diffusion"] = problem.diffusion;
  if (!problem.lyapunov.empty()) {
    p["V"] = problem.lyapunov;
  } else {
    Json m = Json::array();
    for (const auto& row : problem.lyapunov_matrix) {
      Json r = Json::array();
      for (const auto& v : row) r.push_back(number_item(v));
      m.push_back(r);
    }
    p["P"] = m;
  }
  if (!problem.rates.empty()) {
    Json q = Json::array();
    for (const auto& v : problem.rates) q.push_back(number_item(v));
    p["q"] = q;
  }
  if (!problem.constraints.empty()) p["constraints"] = problem.constraints;
  // Every literal of the expressions with the enclosure that the proof evaluated it with.
  std::vector<std::string> texts = problem.drift;
  for (const auto& row : problem.diffusion) texts.insert(texts.end(), row.begin(), row.end());
  if (!problem.lyapunov.empty()) texts.push_back(problem.lyapunov);
  texts.insert(texts.end(), problem.constraints.begin(), problem.constraints.end());
  std::vector<expr::Expr> roots;
  for (const auto& t : texts) roots.push_back(expr::parse_expression(t, problem.variable_names(), problem.constants));
  std::set<std::string> seen;
  Json literals = Json::array();
  for (const expr::detail::Node* n : expr::topological_order(roots)) {
    if (n->op != expr::Op::constant || n->constant.is_integer || !seen.insert(n->constant.text).second) continue;
    literals.push_back(Json{{"value", n->constant.text},
                            {"enclosure", hex_pair(n->constant.enclosure.lower(), n->constant.enclosure.upper())}});
  }
  p["literals"] = literals;

  const CertificateTree::Serialized s = tree.serialize();
  Json out = Json::object();
  out["format"] = "sliver-certificate";
  out["version"] = kCertificateVersion;
  out["command"] = info.command;
  out["problem"] = p;
  if (!info.paved.empty()) out["paved"] = info.paved;
  out["claim"] = info.claim;
  Json root = Json::array();
  for (const Interval& side : tree.root()) root.push_back(hex_pair(side.lower(), side.upper()));
  Json t = Json::object();
  t["root"] = root;
  t["bytes"] = s.bytes.size();
  t["leaves"] = s.leaves;
  t["encoding"] = "zlib+base64";
  t["data"] = pack_bytes(s.bytes);
  Json points = Json::array();
  for (double v : s.split_points) points.push_back(hex(v));
  t["split_points"] = points;
  Json witnesses = Json::array();
  for (const auto& [leaf, point] : s.witnesses) {
    Json pt = Json::array();
    for (double v : point) pt.push_back(hex(v));
    witnesses.push_back(Json{{"leaf", leaf}, {"point", pt}});
  }
  t["witnesses"] = witnesses;
  out["tree"] = t;
  out["proof_seconds"] = json_from_double(info.seconds);
  return out;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  const std::filesystem::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write '" + path + "'");
    f << text;
    f.flush();
    if (!f) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("cannot write '" + path + "'");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error("cannot write '" + path + "': " + ec.message());
  }
}

}  // namespace sliver::verify
