// Three-valued answer of a verified test: proved (a rigorous proof succeeded), refuted (a rigorous
// proof of the opposite succeeded), unknown (neither could be established).
#pragma once

namespace sliver {

enum class Certainty { proved, refuted, unknown };

// "proved", "refuted" or "unknown" (the spelling used in sliver's JSON outputs).
constexpr const char* to_string(Certainty c) {
  switch (c) {
    case Certainty::proved: return "proved";
    case Certainty::refuted: return "refuted";
    default: return "unknown";
  }
}

}  // namespace sliver
