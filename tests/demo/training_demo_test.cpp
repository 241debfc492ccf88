// A training folder of generated annotations (synthesis.h's LoadTrainingObjects): its cancel
// hook (the workbench BN stage's Cancel and `viewaware train`'s Ctrl-C set it).
#include <doctest/doctest.h>
#include <unistd.h>

#include <atomic>
#include <string>
#include <utility>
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
std::string CancelledMessage(const TrainingFolderOptions& options, std::vector<std::string>* warnings) {
  try {
    LoadTrainingObjects(ChairDir(), options, warnings);
  } catch (const TrainingCancelled& e) {
    return e.what();
  }
  return "";
}

TEST_CASE("a set cancel flag stops LoadTrainingObjects before any annotation: nothing returned, why said") {
  std::atomic<bool> cancel{true};
  TrainingFolderOptions options;
  options.cancel = &cancel;
  std::vector<std::string> warnings;
  CHECK(CancelledMessage(options, &warnings) == ChairDir() + ": cancelled after 0 of 8 annotations");
  CHECK(warnings.empty());
  cancel = false;
  CHECK(LoadTrainingObjects(ChairDir(), options, &warnings).size() == kChairs);
}

TEST_CASE("progress is reported before each annotation and after the last, in order") {
  std::vector<std::pair<int, int>> reports;
  TrainingFolderOptions options;
  options.progress = [&](int done, int total) { reports.emplace_back(done, total); };
  std::vector<std::string> warnings;
  REQUIRE(LoadTrainingObjects(ChairDir(), options, &warnings).size() == kChairs);
  REQUIRE(reports.size() == kChairs + 1);
  for (int i = 0; i <= kChairs; ++i) CHECK(reports[i] == std::make_pair(i, kChairs));
}

// The cancel flag is set from the progress callback: at an observable point, not after a
// sleep, so the outcome does not depend on the machine's speed.
TEST_CASE("cancel set while the folder is fitted stops it at the annotation in hand") {
  for (int at : {1, 3, kChairs - 1, kChairs}) {
    INFO("cancelled at " << at);
    std::atomic<bool> cancel{false};
    TrainingFolderOptions options;
    options.cancel = &cancel;
    options.progress = [&](int done, int) {
      if (done == at) cancel = true;
    };
    std::vector<std::string> warnings;
    CHECK(CancelledMessage(options, &warnings) ==
          ChairDir() + ": cancelled after " + std::to_string(at) + " of 8 annotations");
  }
}

}  // namespace
}  // namespace viewaware
