// Reading the fields of a certificate's JSON: a missing field or a value of the wrong type makes the
// file a malformed certificate (MalformedCertificate, exit 2 in `sliver check`), named by `where`.
#pragma once

#include <string>

#include "check/replay.hpp"
#include "numerics/json_input.hpp"

namespace sliver::check {

[[noreturn]] inline void malformed(const std::string& what) { throw MalformedCertificate(what); }

inline const Json& field(const Json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) malformed(where + ": missing '" + key + "'");
  return j.at(key);
}

inline std::string text_of(const Json& j, const std::string& where) {
  if (!j.is_string()) malformed(where + ": expected a string");
  return j.get<std::string>();
}

}  // namespace sliver::check
