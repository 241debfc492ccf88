#include "viewaware/errors.h"

#include <utility>

namespace viewaware {

std::string FormatInputError(const std::string& file, const std::string& field,
                             const std::string& reason) {
  std::string text = file.empty() ? std::string("<input>") : file;
  if (!field.empty()) text += ": " + field;
  text += ": " + reason;
  // One line, always: a reason quoting user data must not break it.
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

InputError::InputError(std::string file, std::string field, std::string reason)
    : std::runtime_error(FormatInputError(file, field, reason)),
      file_(std::move(file)),
      field_(std::move(field)),
      reason_(std::move(reason)) {}

}  // namespace viewaware
