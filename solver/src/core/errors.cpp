#include "viewaware/errors.h"

#include <utility>

namespace viewaware {

size_t Utf8SequenceLength(const std::string& text, size_t i) {
  const unsigned char c = static_cast<unsigned char>(text[i]);
  const size_t length = c < 0x80           ? 1
                        : (c >> 5) == 0x6  ? 2
                        : (c >> 4) == 0xE  ? 3
                        : (c >> 3) == 0x1E ? 4
                                           : 0;
  if (length == 0 || i + length > text.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return 0;
  }
  return length;
}

std::string FormatInputError(const std::string& file, const std::string& field,
                             const std::string& reason) {
  std::string text = file.empty() ? std::string("<input>") : file;
  if (!field.empty()) text += ": " + field;
  text += ": " + reason;
  // One line of text, always: a reason quoting user data (a label, a binary file's first
  // bytes) must not break it. Line breaks become spaces; other control bytes and bytes that
  // are not UTF-8 are written as \xNN; valid UTF-8 (a label in any script) stays.
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const size_t length = Utf8SequenceLength(text, i);
    if (c == '\n' || c == '\r' || c == '\t') {
      out += ' ';
    } else if (length > 0 && c >= 0x20 && c != 0x7F) {
      out.append(text, i, length);
      i += length;
      continue;
    } else {
      static const char kHex[] = "0123456789abcdef";
      out += {'\\', 'x', kHex[c >> 4], kHex[c & 15]};
    }
    ++i;
  }
  return out;
}

InputError::InputError(std::string file, std::string field, std::string reason)
    : std::runtime_error(FormatInputError(file, field, reason)),
      file_(std::move(file)),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

}  // namespace viewaware
