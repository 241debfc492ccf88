// Shared by the libFuzzer targets: the input as text, and the check that a reader's output
// reads back (a property failure aborts, so libFuzzer records the input as a crash).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "viewaware/errors.h"

namespace viewaware::fuzz {

inline std::string AsText(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Aborts with `what` when `ok` is false.
inline void Require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz property violated: %s\n", what);
  std::abort();
}

// The reader `parse(text, origin)` on the input: nullopt when it rejects it (InputError).
// An accepted input must write (`write(value)`) a text that reads back and writes the same
// text again; else abort, naming `what`.
template <typename Parse, typename Write>
auto ReadAndRoundTrip(const std::uint8_t* data, std::size_t size, const char* what, Parse parse,
                      Write write) -> std::optional<decltype(parse(std::string(), "fuzz"))> {
  std::optional<decltype(parse(std::string(), "fuzz"))> value;
  try {
    value = parse(AsText(data, size), "fuzz");
  } catch (const InputError&) {
    return std::nullopt;
  }
  const std::string written = write(*value);
  try {
    Require(write(parse(written, "again")) == written, what);
  } catch (const InputError& e) {
    Require(false, e.what());
  }
  return value;
}

}  // namespace viewaware::fuzz
