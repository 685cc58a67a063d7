// JSON input that keeps the decimal text of numbers.
//
// nlohmann's parser turns 0.1 into the nearest double, which is not 1/10; sliver encloses the written
// decimal instead. parse_json_keeping_decimals() reads a document with the SAX interface, which hands
// over each floating-point number's raw text, and stores every non-integer number as a *decimal
// string*: a JSON string holding the raw text behind a marker character (kDecimalMarker), so the value
// can be told apart from a user's string and turned back into a number for echoing (restore_numbers).
// Objects keep their keys in the order written (ordered_json): the order of "states" is the state order.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "numerics/interval.hpp"

namespace sliver {

using Json = nlohmann::ordered_json;

constexpr char kDecimalMarker = '\x1d';

// Strict: throws std::invalid_argument with a one-line message (and where it is known, the line and
// column, or the key path such as 'states') on malformed JSON, a NUL byte, bytes that are not UTF-8, a
// key written twice in one object, and a string holding U+0000 or the marker U+001D.
Json parse_json_keeping_decimals(std::string_view text);

// Is this value a number stored as its decimal text?
bool is_decimal_number(const Json& value);
// The text of a string value, without the marker for decimal numbers.
std::string json_decimal_string(const Json& value);
// The decimal text of a number (integer, or decimal number) or of a numeric string ("0.1", "0x1p-3",
// "inf"); throws std::invalid_argument naming `what` for anything else.
std::string decimal_text(const Json& value, const std::string& what);
// The tightest interval around that number.
Interval json_enclosure(const Json& value, const std::string& what);
// A copy with decimal numbers turned back into JSON numbers (nearest double), e.g. to echo an id.
Json restore_numbers(const Json& value);
// Throws std::invalid_argument ("unknown key 'k'", plus " in 'where'" when `where` is given) for a
// key of `object` outside `allowed`, and ("'where' must be an object") if it is not an object.
void require_known_keys(const Json& object, const std::set<std::string>& allowed, const std::string& where = "");
// The same check for the plain (key-sorted) nlohmann::json that simulate scenarios are held in.
void require_known_keys(const nlohmann::json& object, const std::set<std::string>& allowed,
                        const std::string& where = "");

// Reads a JSON file with parse_json_keeping_decimals; throws std::invalid_argument naming the path on
// I/O or JSON errors.
Json read_json_file(const std::string& path);

}  // namespace sliver
