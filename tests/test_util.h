// Helpers shared by the test suites.
#pragma once

#include <doctest/doctest.h>

#include <filesystem>
#include <string>

#include "viewaware/errors.h"

namespace viewaware::testing {

// A fresh, empty folder under the build tree's test output folder.
inline std::string FreshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(VIEWAWARE_TEST_OUTPUT_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline std::string SourcePath(const std::string& relative) {
  return (std::filesystem::path(VIEWAWARE_SOURCE_DIR) / relative).string();
}

// Runs `body`, expects an InputError, returns its message ("" and a failed check if none).
template <typename Body>
std::string InputErrorMessage(Body&& body) {
  try {
    body();
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL_CHECK("expected an InputError");
  return "";
}

}  // namespace viewaware::testing
