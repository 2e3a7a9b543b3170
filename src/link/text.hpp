#pragma once
// The link's text rule (docs/protocol.md): well-formed UTF-8 (RFC 3629: no overlong forms,
// surrogates or code points past U+10FFFF) without control characters (C0, DEL, C1), so text from
// a packet can go into a log line or a JSON file as it is.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace workcell::link {

// The length in bytes of the character starting at text[i] when it is allowed, else 0.
inline std::size_t text_character_length(std::string_view text, std::size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  if (lead < 0x20 || lead == 0x7F) return 0;
  if (lead < 0x80) return 1;
  std::size_t continuation = 0;
  std::uint32_t code = 0;
  std::uint32_t smallest = 0;  // below it the form is overlong
  if ((lead & 0xE0) == 0xC0) {
    continuation = 1, code = lead & 0x1Fu, smallest = 0x80;
  } else if ((lead & 0xF0) == 0xE0) {
    continuation = 2, code = lead & 0x0Fu, smallest = 0x800;
  } else if ((lead & 0xF8) == 0xF0) {
    continuation = 3, code = lead & 0x07u, smallest = 0x10000;
  } else {
    return 0;
  }
  if (text.size() - i <= continuation) return 0;
  for (std::size_t k = 1; k <= continuation; ++k) {
    const auto byte = static_cast<unsigned char>(text[i + k]);
    if ((byte & 0xC0) != 0x80) return 0;
    code = code << 6 | (byte & 0x3Fu);
  }
  if (code < smallest || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF) || code < 0xA0) return 0;
  return continuation + 1;
}

inline bool is_text(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = text_character_length(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

}  // namespace workcell::link
