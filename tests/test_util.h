// Helpers shared by the test suites.
#pragma once

#include <doctest/doctest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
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

// A LabelMe annotation's JSON with its up point moved onto its origin (a frame that does not
// calibrate) and its imagePath set to `image_path`.
inline std::string WithUpOnOrigin(const std::string& labelme_json, const std::string& image_path) {
  nlohmann::json doc = nlohmann::json::parse(labelme_json);
  nlohmann::json origin;
  for (const auto& shape : doc["shapes"]) {
    if (shape["label"] == "origin") origin = shape["points"];
  }
  for (auto& shape : doc["shapes"]) {
    if (shape["label"] == "up") shape["points"] = origin;
  }
  doc["imagePath"] = image_path;
  return doc.dump();
}

}  // namespace viewaware::testing
