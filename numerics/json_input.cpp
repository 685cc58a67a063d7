#include "numerics/json_input.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"

namespace sliver {
namespace {

// Builds an ordered_json DOM; floats become decimal strings.
class DecimalKeepingBuilder : public nlohmann::json_sax<Json> {
 public:
  explicit DecimalKeepingBuilder(Json& root) : root_(root) {}

  bool null() override { return add(Json(nullptr)); }
  bool boolean(bool v) override { return add(Json(v)); }
  bool number_integer(number_integer_t v) override { return add(Json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return add(Json(v)); }
  bool number_float(number_float_t, const string_t& raw) override {
    return add(Json(std::string(1, kDecimalMarker) + raw));
  }
  bool string(string_t& v) override { return add(Json(v)); }
  bool binary(binary_t&) override { return add(Json(nullptr)); }
  bool start_object(std::size_t) override {
    open(Json::object());
    keys_.emplace_back();
    return true;
  }
  bool key(string_t& k) override {
    // A repeated key is an error, not a silent overwrite; the set also keeps insertion linear
    // (ordered_json's own operator[] searches the keys one by one).
    if (!keys_.back().insert(k).second) throw std::invalid_argument("duplicate key '" + k + "'");
    key_ = k;
    return true;
  }
  bool end_object() override {
    keys_.pop_back();
    return close();
  }
  bool start_array(std::size_t) override { return open(Json::array()); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    throw std::invalid_argument(e.what());
  }

 private:
  Json* place(Json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Json& parent = *stack_.back();
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    auto& members = static_cast<Json::object_t::Container&>(parent.get_ref<Json::object_t&>());
    members.emplace_back(key_, std::move(v));
    return &members.back().second;
  }
  bool add(Json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(Json&& v) {
    stack_.push_back(place(std::move(v)));
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  Json& root_;
  std::vector<Json*> stack_;
  std::vector<std::unordered_set<std::string>> keys_;  // keys so far of each open object
  std::string key_;
};

}  // namespace

Json parse_json_keeping_decimals(std::string_view text) {
  Json root;
  DecimalKeepingBuilder builder(root);
  try {
    Json::sax_parse(text.begin(), text.end(), &builder);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(e.what());
  }
  return root;
}

bool is_decimal_number(const Json& value) {
  if (!value.is_string()) return false;
  const auto& s = value.get_ref<const std::string&>();
  return !s.empty() && s[0] == kDecimalMarker;
}

std::string json_decimal_string(const Json& value) {
  const auto& s = value.get_ref<const std::string&>();
  return is_decimal_number(value) ? s.substr(1) : s;
}

std::string decimal_text(const Json& value, const std::string& what) {
  std::string text;
  if (value.is_string()) text = json_decimal_string(value);
  else if (value.is_number_integer()) text = std::to_string(value.get<long long>());
  else if (value.is_number_unsigned()) text = std::to_string(value.get<unsigned long long>());
  else if (value.is_number_float()) text = format_double(value.get<double>());
  else throw std::invalid_argument(what + ": expected a number, got " + std::string(value.type_name()));
  if (!is_number_text(text)) throw std::invalid_argument(what + ": not a number: '" + text + "'");
  return text;
}

Interval json_enclosure(const Json& value, const std::string& what) {
  return enclose_decimal(decimal_text(value, what));
}

Json restore_numbers(const Json& value) {
  if (is_decimal_number(value)) {
    const std::string text = json_decimal_string(value);
    NearestRounding nearest;  // strtod rounds in the current mode
    return Json(std::strtod(text.c_str(), nullptr));
  }
  if (value.is_array() || value.is_object()) {
    Json copy = value;
    for (auto& item : copy) item = restore_numbers(item);
    return copy;
  }
  return value;
}

void require_known_keys(const Json& object, const std::set<std::string>& allowed, const std::string& where) {
  if (!object.is_object()) throw std::invalid_argument("'" + where + "' must be an object");
  for (const auto& [key, value] : object.items())
    if (!allowed.count(key))
      throw std::invalid_argument("unknown key '" + key + "'" + (where.empty() ? "" : " in '" + where + "'"));
}

Json read_json_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot read " + path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    return parse_json_keeping_decimals(buffer.str());
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace sliver
