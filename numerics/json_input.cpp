#include "numerics/json_input.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

#include "numerics/decimal.hpp"
#include "numerics/rounding.hpp"

namespace sliver {
namespace {

std::string position(std::string_view text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++column;  // columns count characters, not continuation bytes
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Length of the well-formed UTF-8 sequence at text[i] (RFC 3629: no overlong forms, no surrogates,
// nothing above U+10FFFF), 0 if it is not one.
std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return i + k < text.size() ? static_cast<unsigned char>(text[i + k]) : 0u; };
  const unsigned b0 = byte(0);
  const auto continuation = [&](std::size_t k, unsigned lo = 0x80, unsigned hi = 0xBF) {
    const unsigned b = byte(k);
    return i + k < text.size() && b >= lo && b <= hi;
  };
  if (b0 < 0x80) return 1;
  if (b0 >= 0xC2 && b0 <= 0xDF) return continuation(1) ? 2 : 0;
  if (b0 >= 0xE0 && b0 <= 0xEF) {
    const unsigned lo = b0 == 0xE0 ? 0xA0 : 0x80, hi = b0 == 0xED ? 0x9F : 0xBF;
    return continuation(1, lo, hi) && continuation(2) ? 3 : 0;
  }
  if (b0 >= 0xF0 && b0 <= 0xF4) {
    const unsigned lo = b0 == 0xF0 ? 0x90 : 0x80, hi = b0 == 0xF4 ? 0x8F : 0xBF;
    return continuation(1, lo, hi) && continuation(2) && continuation(3) ? 4 : 0;
  }
  return 0;
}

// nlohmann stops at a NUL byte as if the text ended there and quotes raw bytes in its messages, so
// both are caught before it runs, with a position instead of the bytes.
void require_clean_text(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '\0') throw std::invalid_argument("NUL byte at " + position(text, i));
    const std::size_t n = utf8_sequence_length(text, i);
    if (n == 0) throw std::invalid_argument("invalid UTF-8 at " + position(text, i));
    i += n;
  }
}

std::string quoted_path(const std::vector<std::string>& keys) {
  std::string path;
  for (const auto& k : keys) path += (path.empty() || k == "[]" ? "" : ".") + k;
  return path.empty() ? "" : " in '" + path + "'";
}

// Builds an ordered_json DOM; floats become decimal strings. Rejects what nlohmann accepts but a spec
// must not contain: a key written twice (nlohmann keeps one of them silently) and, in strings, the
// escapes \u0000 (names end there in C interfaces) and \u001d (the decimal marker). Each open object
// keeps a hash set of its keys and members are appended to ordered_map's vector directly, so reading
// is linear in the size of the text (ordered_map's own insert searches the keys one by one).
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
  bool string(string_t& v) override {
    if (!stack_.empty()) path_.push_back(stack_.back().container->is_array() ? "[]" : key_);
    check_characters(v, "string");
    if (!stack_.empty()) path_.pop_back();
    return add(Json(v));
  }
  bool binary(binary_t&) override { return add(Json(nullptr)); }
  bool start_object(std::size_t) override { return open(Json::object()); }
  bool key(string_t& k) override {
    check_characters(k, "key");
    if (!stack_.back().keys.insert(k).second)
      throw std::invalid_argument("duplicate key '" + k + "'" + quoted_path(path_));
    key_ = k;
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(Json::array()); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    // Without nlohmann's "[json.exception.parse_error.101] " prefix.
    const std::string what = e.what();
    const auto end = what.rfind("[json.exception.", 0) == 0 ? what.find("] ") : std::string::npos;
    throw std::invalid_argument(end == std::string::npos ? what : what.substr(end + 2));
  }

 private:
  struct Frame {
    Json* container;
    std::unordered_set<std::string> keys;  // of an object
  };
  using Members = std::vector<std::pair<const std::string, Json>>;

  // Only the innermost open container grows, so the pointers to the open ones stay valid.
  Json* place(Json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Json& parent = *stack_.back().container;
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    Members& members = *parent.get_ptr<Json::object_t*>();
    members.emplace_back(key_, std::move(v));
    return &members.back().second;
  }
  bool add(Json&& v) {
    place(std::move(v));
    return true;
  }
  bool open(Json&& v) {
    // The path of a container in an object gets its key; one in an array gets "[]".
    if (!stack_.empty()) path_.push_back(stack_.back().container->is_array() ? "[]" : key_);
    Json* container = place(std::move(v));
    stack_.push_back(Frame{container, {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    if (!path_.empty()) path_.pop_back();
    return true;
  }
  void check_characters(const std::string& v, const char* what) const {
    for (const char c : v)
      if (c == '\0' || c == kDecimalMarker) {
        char code[8];
        std::snprintf(code, sizeof code, "U+%04X", static_cast<unsigned>(static_cast<unsigned char>(c)));
        throw std::invalid_argument(std::string("control character ") + code + " in a " + what +
                                    quoted_path(path_));
      }
  }

  Json& root_;
  std::vector<Frame> stack_;
  std::vector<std::string> path_;
  std::string key_;
};

}  // namespace

Json parse_json_keeping_decimals(std::string_view text) {
  require_clean_text(text);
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

namespace {
template <class AnyJson>
void require_known_keys_of(const AnyJson& object, const std::set<std::string>& allowed, const std::string& where) {
  if (!object.is_object()) throw std::invalid_argument("'" + where + "' must be an object");
  for (const auto& [key, value] : object.items())
    if (!allowed.count(key))
      throw std::invalid_argument("unknown key '" + key + "'" + (where.empty() ? "" : " in '" + where + "'"));
}
}  // namespace

void require_known_keys(const Json& object, const std::set<std::string>& allowed, const std::string& where) {
  require_known_keys_of(object, allowed, where);
}

void require_known_keys(const nlohmann::json& object, const std::set<std::string>& allowed,
                        const std::string& where) {
  require_known_keys_of(object, allowed, where);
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
