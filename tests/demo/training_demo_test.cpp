// A training folder of generated annotations (synthesis.h's LoadTrainingObjects): its cancel
// hook (the workbench BN stage's Cancel and `viewaware train`'s Ctrl-C set it).
#include <doctest/doctest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "test_util.h"
#include "viewaware/demo.h"
#include "viewaware/synthesis.h"

namespace viewaware {
namespace {

constexpr int kChairs = 8;

// Eight demo chairs, generated once per process (ctest runs test cases in parallel processes).
const std::string& ChairDir() {
  static const std::string dir = [] {
    const std::string out = testing::FreshDir("training_demo_" + std::to_string(::getpid()));
    DemoOptions options;
    options.category = "chair";
    options.count = kChairs;
    options.seed = 3;
    GenerateDemoDataset(options, out);
    return out + "/chair";
  }();
  return dir;
}

// LoadTrainingObjects' TrainingCancelled message, "" when it returned.
std::string CancelledMessage(const std::atomic<bool>* cancel, std::vector<std::string>* warnings) {
  try {
    LoadTrainingObjects(ChairDir(), "", 4, warnings, {}, cancel);
  } catch (const TrainingCancelled& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("a set cancel flag stops LoadTrainingObjects before any annotation: nothing returned, why said") {
  std::atomic<bool> cancel{true};
  std::vector<std::string> warnings;
  CHECK(CancelledMessage(&cancel, &warnings) == ChairDir() + ": cancelled after 0 of 8 annotations");
  CHECK(warnings.empty());
  cancel = false;
  CHECK(LoadTrainingObjects(ChairDir(), "", 4, &warnings, {}, &cancel).size() == kChairs);
}

TEST_CASE("cancel set while the folder is fitted stops it at the annotation in hand") {
  std::vector<std::string> warnings;
  const std::string dir = ChairDir();
  const auto start = std::chrono::steady_clock::now();
  LoadTrainingObjects(dir, "", 4, &warnings);
  const auto full = std::chrono::steady_clock::now() - start;
  std::atomic<bool> cancel{false};
  std::thread canceller([&] {
    std::this_thread::sleep_for(full / 4);
    cancel = true;
  });
  const std::string message = CancelledMessage(&cancel, &warnings);
  canceller.join();
  const std::string prefix = ChairDir() + ": cancelled after ";
  REQUIRE(message.rfind(prefix, 0) == 0);
  const int done = std::stoi(message.substr(prefix.size()));
  CHECK(done < kChairs);
  CHECK(message == prefix + std::to_string(done) + " of 8 annotations");
}

}  // namespace
}  // namespace viewaware
