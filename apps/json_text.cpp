#include "apps/json_text.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace tide {
namespace {

// The UTF-8 sequence at the start of `text` (Unicode 15, Table 3-7: no overlong forms, no
// surrogates, nothing above U+10FFFF): its length and whether it is well formed. An ill-formed
// one is its maximal subpart (the longest start of some well-formed sequence; at least the
// first byte), which Unicode's "U+FFFD substitution of maximal subparts" (Sec. 3.9) replaces
// by one U+FFFD: E2 82 cut short is one replacement, not two.
struct Utf8Sequence {
  std::size_t length = 1;
  bool well_formed = true;
};
Utf8Sequence utf8_sequence(std::string_view text) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(0);
  if (lead < 0x80) return {1, true};
  std::size_t length = 0;
  unsigned char low = 0x80, high = 0xBF;  // the second byte's range
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    if (lead == 0xE0) low = 0xA0;
    if (lead == 0xED) high = 0x9F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    if (lead == 0xF0) low = 0x90;
    if (lead == 0xF4) high = 0x8F;
  } else {
    return {1, false};  // never a lead byte
  }
  for (std::size_t k = 1; k < length; ++k) {
    const bool fits = k < text.size() && byte(k) >= (k == 1 ? low : 0x80) &&
                      byte(k) <= (k == 1 ? high : 0xBF);
    if (!fits) return {k, false};
  }
  return {length, true};
}

}  // namespace

std::string json_string(std::string_view text) {
  std::string out = "\"";
  while (!text.empty()) {
    const char c = text.front();
    const Utf8Sequence sequence = utf8_sequence(text);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(c));
      out += escape;
    } else if (!sequence.well_formed) {
      out += "\\ufffd";
    } else {
      out += text.substr(0, sequence.length);
    }
    text.remove_prefix(sequence.length);
  }
  return out + "\"";
}

// std::to_string printed 9.4e-11 as 0.000000.
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  std::array<char, 32> text{};
  const auto end = std::to_chars(text.data(), text.data() + text.size(), v).ptr;
  return std::string(text.data(), end);
}

}  // namespace tide
