// The BN stage's test data: eight demo chairs (seed 1) and the model `viewaware train` writes
// for them, as `viewaware demo --out D --category chair --count 8 --seed 1` then
// `viewaware train D/chair --out D/chair_model.json` would (sources relative to the model).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "test_util.h"
#include "viewaware/demo.h"
#include "viewaware/file_io.h"
#include "viewaware/synthesis.h"

namespace viewaware::testing {

inline constexpr int kBnDemoImages = 8;

// Generated once per test process (same seed: the same files, and goldens, in every process).
inline const std::string& BnDemoDir() {
  static const std::string dir = [] {
    namespace fs = std::filesystem;
    const std::string out =
        (fs::path(VIEWAWARE_TEST_OUTPUT_DIR) / ("bn_demo_" + std::to_string(::getpid()))).string();
    fs::remove_all(out);
    DemoOptions options;
    options.seed = 1;
    options.category = "chair";
    options.count = kBnDemoImages;
    GenerateDemoDataset(options, out);
    std::vector<std::string> warnings;
    const std::vector<ImageObject> objects = LoadTrainingObjects(out + "/chair", {}, &warnings);
    TrainingSet data = ExtractFeatures(FeatureOptions(), LoadCategorySpec(objects.front().category), objects);
    BnModel model;
    StructureSearchSummary search;
    SearchStructure(StructureSearchOptions(), data, &model, &search);
    for (Observation& o : data.observations) {
      o.source = fs::absolute(o.source).lexically_normal().lexically_relative(fs::absolute(out)).string();
    }
    WriteFileAtomically(out + "/chair_model.json", BnModelToJson(model, data, &search).dump(1) + "\n");
    return out;
  }();
  return dir;
}

inline std::string BnModelPath() { return BnDemoDir() + "/chair_model.json"; }

}  // namespace viewaware::testing
