// printf into a std::string, for the CLI's reports and the workbench's panels.
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

namespace viewaware {

// At most 1023 characters (longer text is cut): one line or one table row.
inline std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
inline std::string Format(const char* format, ...) {
  char text[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof(text), format, args);
  va_end(args);
  return text;
}

}  // namespace viewaware
