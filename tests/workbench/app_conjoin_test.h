// The compose stage's test data: three demo chairs with their compose cases (seed 1).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include "test_util.h"
#include "viewaware/demo.h"

namespace viewaware::testing {

// Generated once per test process (ctest runs test cases in parallel processes); the
// files are the same in every process (same seed), so goldens rendered from them are too.
inline const std::string& ComposeDemoDir() {
  static const std::string dir = [] {
    const std::string out = (std::filesystem::path(VIEWAWARE_TEST_OUTPUT_DIR) /
                             ("conjoin_demo_" + std::to_string(::getpid())))
                                .string();
    std::filesystem::remove_all(out);
    DemoOptions options;
    options.seed = 1;
    options.category = "chair";
    options.count = 3;
    options.compose_cases = true;
    GenerateDemoDataset(options, out);
    return out;
  }();
  return dir;
}

inline std::string ComposeCase(int k) {
  return ComposeDemoDir() + "/chair/composites/case_0" + std::to_string(k) + ".spec.json";
}

}  // namespace viewaware::testing
