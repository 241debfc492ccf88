// Errors for bad input: every message names the file, the field (or shape index) and the
// reason, on one line, as "FILE: FIELD: REASON". Infrastructure of every stage (no section
// of the paper).
//
// Two tiers (STYLE.md): programmer misuse asserts; bad data or options throw InputError from
// the readers and builders below, which the CLI turns into exit code 2 and the workbench into
// an error popup.
#pragma once

#include <stdexcept>
#include <string>

namespace viewaware {

class InputError : public std::runtime_error {
 public:
  // `field` may be empty when the whole file is at fault (e.g. it does not exist).
  InputError(std::string file, std::string field, std::string reason);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, field_, reason_;
};

// "FILE: FIELD: REASON" (or "FILE: REASON" with an empty field), on one line of text: line
// breaks and tabs become spaces, other control bytes and bytes that are not UTF-8 (a binary
// file's, quoted) are escaped as \xNN.
std::string FormatInputError(const std::string& file, const std::string& field,
                             const std::string& reason);

// The length (1 to 4) of the UTF-8 sequence starting at text[i]; 0 when it is not one.
size_t Utf8SequenceLength(const std::string& text, size_t i);

}  // namespace viewaware
