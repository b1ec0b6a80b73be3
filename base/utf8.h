// Cutting text that came from a client to a length without breaking it: protobuf's string
// fields must hold valid UTF-8 (a summary with a broken character could not be printed as
// JSON), so a cut backs off to the start of the character it would split.
#ifndef UAVRECON_BASE_UTF8_H_
#define UAVRECON_BASE_UTF8_H_

#include <cstddef>
#include <string>
#include <string_view>

namespace uavrecon::base {

// The longest prefix of `text` of at most `max_bytes` bytes that ends between characters
// (`text` is assumed to be valid UTF-8, as protobuf strings parsed from the wire are).
inline std::string TruncateUtf8(std::string_view text, size_t max_bytes) {
  if (text.size() <= max_bytes) return std::string(text);
  size_t end = max_bytes;
  // A continuation byte (10xxxxxx) belongs to the character that started before it.
  while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  return std::string(text.substr(0, end));
}

}  // namespace uavrecon::base

#endif  // UAVRECON_BASE_UTF8_H_
