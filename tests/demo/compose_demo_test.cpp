// The compose stage end to end on generated data: its bad-input errors, and a composed demo
// case against its true composite.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "test_util.h"
#include "viewaware/category.h"
#include "viewaware/compose.h"
#include "viewaware/compose_evaluation.h"
#include "viewaware/demo.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"
#include "viewaware/synthesis.h"

namespace viewaware {
namespace {

namespace fs = std::filesystem;
using testing::FreshDir;
using testing::InputErrorMessage;

// Four chairs and two cups, generated once for every test here.
const std::string& DemoDir() {
  static const std::string dir = [] {
    // One folder per process: ctest runs the test cases in parallel processes.
    const std::string out = FreshDir("compose_demo_" + std::to_string(::getpid()));
    DemoOptions options;
    options.compose_cases = true;
    options.count = 4;
    options.category = "chair";
    GenerateDemoDataset(options, out);
    options.count = 2;
    options.category = "cup";
    GenerateDemoDataset(options, out);
    return out;
  }();
  return dir;
}

std::string WriteSpec(const std::string& name, const std::string& text) {
  const std::string path = DemoDir() + "/chair/" + name;
  WriteFileAtomically(path, text);
  return path;
}

std::string ErrorOf(const std::string& spec_path) {
  return InputErrorMessage([&] {
    SourceCache cache;
    PrepareComposition(ReadComposeSpec(spec_path), ComposeOptions(), &cache);
  });
}

TEST_CASE("the demo writes compose cases with their true composites") {
  const std::string folder = DemoDir() + "/chair/composites";
  REQUIRE(fs::exists(folder + "/case_01.spec.json"));
  const ComposeSpec spec = ReadComposeSpec(folder + "/case_01.spec.json");
  CHECK(spec.category == "chair");
  CHECK(!spec.parts.empty());
  CHECK(spec.extra["truth"]["labels"].contains("seat#1"));
  const Image truth = ReadImage(folder + "/case_01.truth.png", true);
  CHECK(truth.channels == 4);
  CHECK(truth.width == 640);
}

TEST_CASE("a lamp's true composite: the imported base stays on the imported pole") {
  // Lamp case_01 swaps the base and the pole (the base type is the shade, the base attaches
  // to the pole). Each placed only in the place of the part it replaced left the imported
  // pole (another height) hanging from the shade and the imported base on the ground: the
  // two did not touch in the truth.
  const std::string out = FreshDir("compose_demo_lamp_" + std::to_string(::getpid()));
  DemoOptions options;
  options.compose_cases = true;
  options.count = 3;
  options.category = "lamp";
  GenerateDemoDataset(options, out);
  const ComposeSpec spec = ReadComposeSpec(out + "/lamp/composites/case_01.spec.json");
  std::vector<std::string> swapped;
  for (const ComposePart& part : spec.parts) swapped.push_back(part.component);
  std::sort(swapped.begin(), swapped.end());
  REQUIRE(swapped == std::vector<std::string>{"base", "pole"});
  CHECK(spec.extra["truth"]["view_angle_deg"].contains("pole"));
  const CompositeTruth truth = ReadCompositeTruth(spec);
  const int base = truth.levels.at("base#1"), pole = truth.levels.at("pole#1");
  int base_pixels = 0, touching = 0;  // base pixels with a pole pixel within 2 px
  for (int y = 0; y < truth.labels.height; ++y) {
    for (int x = 0; x < truth.labels.width; ++x) {
      if (truth.labels.at(x, y)[0] != base) continue;
      ++base_pixels;
      bool near = false;
      for (int dy = -2; dy <= 2 && !near; ++dy) {
        for (int dx = -2; dx <= 2 && !near; ++dx) {
          const int u = x + dx, v = y + dy;
          near = u >= 0 && v >= 0 && u < truth.labels.width && v < truth.labels.height &&
                 truth.labels.at(u, v)[0] == pole;
        }
      }
      touching += near;
    }
  }
  CHECK(base_pixels > 100);
  CHECK(touching > 5);
}

TEST_CASE("bad compose specs: one line naming the spec, the field and the reason") {
  const std::string dir = DemoDir() + "/chair/";
  std::string spec = WriteSpec("lacks.spec.json",
                               R"({"category": "chair", "base": "chair_01.json",
                                   "parts": [{"component": "back#2", "from": "chair_02.json"}]})");
  CHECK(ErrorOf(spec).rfind(spec + ": parts[0].component: chair_02.json has no component "
                                   "\"back#2\" (it has: ",
                            0) == 0);
  spec = WriteSpec("missing.spec.json",
                   R"({"category": "chair", "base": "chair_01.json",
                       "parts": [{"component": "back", "from": "nowhere.json"}]})");
  CHECK(ErrorOf(spec) == spec + ": parts[0].from: no such file: " + dir + "nowhere.json");
  spec = WriteSpec("category.spec.json",
                   R"({"category": "chair", "base": "chair_01.json",
                       "parts": [{"component": "back", "from": "../cup/cup_01.json"}]})");
  CHECK(ErrorOf(spec) == spec + ": parts[0].from: " + DemoDir() +
                             "/cup/cup_01.json is a cup, not a chair");
  spec = WriteSpec("type.spec.json",
                   R"({"category": "chair", "base": "chair_01.json",
                       "parts": [{"component": "wing", "from": "chair_02.json"}]})");
  CHECK(ErrorOf(spec) == spec + ": parts[0].component: \"wing\" is not a component type of chair");
  // A source whose frame does not calibrate: its up point on its origin.
  WriteFileAtomically(dir + "broken.json",
                      testing::WithUpOnOrigin(ReadFileToString(dir + "chair_02.json"),
                                              "chair_02.png"));
  spec = WriteSpec("calibrate.spec.json",
                   R"({"category": "chair", "base": "chair_01.json",
                       "parts": [{"component": "back", "from": "broken.json"}]})");
  const std::string message = ErrorOf(spec);
  CHECK(message.rfind(spec + ": parts[0].from: ", 0) == 0);
  CHECK(message.find("up") != std::string::npos);
}

TEST_CASE("a part with no slot to connect to is an error") {
  // The chair spec without its seat-back slot: an imported back has nothing to meet.
  CategorySpec chair = LoadCategorySpec("chair");
  chair.slots.erase(std::remove_if(chair.slots.begin(), chair.slots.end(),
                                   [](const SlotPairing& s) { return s.guest == "back"; }),
                    chair.slots.end());
  WriteFileAtomically(DemoDir() + "/chair/no_back_slot.category.json", CategorySpecToJson(chair));
  const std::string spec = WriteSpec(
      "noslot.spec.json",
      R"({"category": "no_back_slot.category.json", "base": "chair_01.json",
          "parts": [{"component": "back", "from": "chair_02.json"}]})");
  const std::string message = InputErrorMessage([&] {
    SourceCache cache;
    PrepareComposition(ReadComposeSpec(spec), ComposeOptions(), &cache);
  });
  CHECK(message == spec + ": parts[0].component: back#1 from chair_02.json has no slot to "
                          "connect to in the composite");
}

TEST_CASE("a demo case composes view-aware close to its truth, better than direct") {
  const std::string path = DemoDir() + "/chair/composites/case_01.spec.json";
  const ComposeSpec spec = ReadComposeSpec(path);
  SourceCache cache;
  Composition view_aware, direct;
  ComposeOptions options;
  REQUIRE(Compose(spec, options, &cache, &view_aware));
  CHECK(cache.size() >= 2);
  const int fitted = cache.size();
  options.direct = true;
  Compose(spec, options, &cache, &direct);
  CHECK(cache.size() == fitted);  // the sources were fitted once
  CHECK(view_aware.solve.termination == Termination::kConvergence);
  CHECK(view_aware.after.total() <= view_aware.before.total());
  CHECK(direct.solve.termination == Termination::kNotRun);
  // Every component reached by the BFS, in order from the seat.
  for (const ComposedComponent& part : view_aware.components) CHECK(part.bfs_order >= 0);
  CHECK(view_aware.components[view_aware.bfs.front().from].type == "seat");
  // Whole-object IoU against the truth.
  const Image truth = ReadImage(DemoDir() + "/chair/composites/case_01.truth.png", true);
  const double va = SilhouetteIoU(view_aware.composite, truth);
  const double pasted = SilhouetteIoU(direct.composite, truth);
  MESSAGE("case_01 IoU: view-aware " << va << ", direct " << pasted);
  // Generator 5's case_01 (back from 62, legs from 63 degrees round): 0.76 against 0.58.
  CHECK(va > 0.7);
  CHECK(va > pasted + 0.1);
  // Slot-point centres meet after the 2D conjoin (a few pixels at most: 8.9 px for the worst
  // pair of the generator-3 case_01 before the tolerance below), and half of them exactly:
  // contact points within the contact tolerance of the partner are not pushed (pushing them
  // too left a median of about 1.9 px here).
  std::vector<double> gaps = ContactGapsPx(view_aware);
  for (double gap : gaps) CHECK(gap < 10.0);
  REQUIRE(!gaps.empty());
  std::sort(gaps.begin(), gaps.end());
  MESSAGE("case_01 contact gaps: median " << gaps[gaps.size() / 2] << " px");
  CHECK(gaps[gaps.size() / 2] <= 1.0);
}

// train's fit cache entries (LoadTrainingObjects with a cache_dir): no textures; compose
// reads them, computes the textures and rewrites them, and composes the same pixels.
TEST_CASE("the fit cache entries train writes (no textures) compose the same pixels, and are completed") {
  const std::string path = DemoDir() + "/chair/composites/case_01.spec.json";
  const ComposeSpec spec = ReadComposeSpec(path);
  SourceCache fresh;
  Composition reference;
  REQUIRE(Compose(spec, ComposeOptions(), &fresh, &reference));
  ComposeOptions options;
  options.cache_dir = FreshDir("fit_cache_train_" + std::to_string(::getpid()));
  // train's fit of the folder: every annotation written, geometry and colours only.
  TrainingFolderUse use;
  std::vector<std::string> warnings;
  TrainingFolderOptions folder;
  folder.cache_dir = options.cache_dir;
  const std::vector<ImageObject> objects = LoadTrainingObjects(DemoDir() + "/chair", folder, &warnings, &use);
  CHECK(use.cache_read == 0);
  CHECK(use.cache_written == static_cast<int>(objects.size()));
  for (const ImageObject& object : objects) {
    for (const Component& component : object.components) CHECK(component.texture.empty());
  }
  SourceCache cache1, cache2;
  Composition first, second;
  REQUIRE(Compose(spec, options, &cache1, &first));
  const int sources = cache1.size();
  const int themes = static_cast<int>(first.color.dataset->themes.size());
  CHECK(cache1.disk_hits() == sources);  // read; their textures computed, the entries rewritten
  CHECK(cache1.disk_writes() == sources + themes);
  CHECK(first.composite.pixels == reference.composite.pixels);
  REQUIRE(Compose(spec, options, &cache2, &second));
  CHECK(cache2.disk_hits() == sources + themes);
  CHECK(cache2.disk_writes() == 0);
  CHECK(second.composite.pixels == reference.composite.pixels);
  // And a second train reads them all, textures or not.
  TrainingFolderUse again;
  LoadTrainingObjects(DemoDir() + "/chair", folder, &warnings, &again);
  CHECK(again.cache_read == static_cast<int>(objects.size()));
  CHECK(again.cache_written == 0);
}

// The on-disk fit cache (ComposeOptions::cache_dir): a second run reads every source and
// theme from it and composes the same pixels; an edited annotation misses; a corrupt entry
// is ignored and rewritten.
TEST_CASE("the fit cache: a dataset is fitted once across runs, corrupt entries ignored") {
  const std::string path = DemoDir() + "/chair/composites/case_01.spec.json";
  const ComposeSpec spec = ReadComposeSpec(path);
  ComposeOptions uncached;
  SourceCache fresh;
  Composition reference;
  REQUIRE(Compose(spec, uncached, &fresh, &reference));
  CHECK(fresh.disk_hits() == 0);
  CHECK(fresh.disk_writes() == 0);

  ComposeOptions options;
  options.cache_dir = FreshDir("fit_cache_" + std::to_string(::getpid()));
  Composition first, second;
  SourceCache cache1, cache2;
  REQUIRE(Compose(spec, options, &cache1, &first));
  CHECK(cache1.disk_hits() == 0);
  const int sources = cache1.size();
  const int themes = static_cast<int>(first.color.dataset->themes.size());
  CHECK(cache1.disk_writes() == sources + themes);
  REQUIRE(Compose(spec, options, &cache2, &second));
  CHECK(cache2.disk_hits() == sources + themes);
  CHECK(cache2.disk_writes() == 0);
  for (const auto& source : second.sources) CHECK(source->from_disk_cache);
  // Restored sources compose the very same pixels as fitted ones.
  CHECK(second.composite.pixels == reference.composite.pixels);
  CHECK(second.labels.pixels == reference.labels.pixels);
  CHECK(first.composite.pixels == reference.composite.pixels);
  // compose's fast PNG writer round-trips (RGBA; the 1-channel labels decode as grey RGB).
  const Image decoded = DecodeImage(EncodeCompositePng(second.composite), "composite");
  CHECK(decoded.channels == 4);
  CHECK(decoded.pixels == second.composite.pixels);
  const Image labels = DecodeImage(EncodeCompositePng(second.labels), "labels");
  REQUIRE(labels.pixels.size() == 3 * second.labels.pixels.size());
  int differing = 0;
  for (size_t i = 0; i < second.labels.pixels.size(); ++i) {
    differing += labels.pixels[3 * i] != second.labels.pixels[i];
  }
  CHECK(differing == 0);
  for (size_t s = 0; s < second.sources.size(); ++s) {
    const ImageObject& restored = second.sources[s]->object;
    const ImageObject& fitted = reference.sources[s]->object;
    CHECK(restored.camera->focal == fitted.camera->focal);
    for (size_t c = 0; c < fitted.components.size(); ++c) {
      CHECK(restored.components[c].proxy->center == fitted.components[c].proxy->center);
      CHECK(restored.components[c].texture.pixels == fitted.components[c].texture.pixels);
      CHECK(restored.components[c].major_color_lab == fitted.components[c].major_color_lab);
    }
  }

  // Every entry corrupted: each is ignored (a miss), recomputed and rewritten.
  int corrupted = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(options.cache_dir)) {
    WriteFileAtomically(entry.path().string(), corrupted % 2 ? "{\"format\": 3" : "{}");
    ++corrupted;
  }
  CHECK(corrupted == sources + themes);
  SourceCache cache3;
  Composition third;
  REQUIRE(Compose(spec, options, &cache3, &third));
  CHECK(cache3.disk_hits() == 0);
  CHECK(cache3.disk_writes() == sources + themes);
  CHECK(third.composite.pixels == reference.composite.pixels);

  // Another option (here the calibration's focal prior weight) is another key: a miss for
  // the sources, the themes (which do not depend on it) still hit.
  options.calibration.focal_prior_weight = 0.2;
  SourceCache cache4;
  Composition fourth;
  REQUIRE(Compose(spec, options, &cache4, &fourth));
  CHECK(cache4.disk_hits() == themes);
  CHECK(cache4.disk_writes() == sources);
}

TEST_CASE("evaluate-compose through the fit cache: a warm run fits nothing, every figure equal") {
  ComposeEvaluationOptions options;
  options.compose.cache_dir = FreshDir("evaluate_cache_" + std::to_string(::getpid()));
  const ComposeDirectoryEvaluation cold = EvaluateComposeDirectory(DemoDir(), options);
  const ComposeDirectoryEvaluation warm = EvaluateComposeDirectory(DemoDir(), options);
  CHECK(cold.disk_hits == 0);
  CHECK(cold.disk_writes > 0);
  CHECK(warm.disk_hits == cold.disk_writes);  // colour off: fit entries only, each read once
  CHECK(warm.disk_writes == 0);
  REQUIRE(cold.cases.size() == warm.cases.size());
  REQUIRE(cold.cases.size() >= 3);
  for (size_t k = 0; k < cold.cases.size(); ++k) {
    CAPTURE(cold.cases[k].spec);
    CHECK(cold.cases[k].error == warm.cases[k].error);
    for (const auto& [a, b] : {std::pair{&cold.cases[k].view_aware, &warm.cases[k].view_aware},
                               std::pair{&cold.cases[k].direct, &warm.cases[k].direct}}) {
      CHECK(a->iou == b->iou);
      CHECK(a->component_iou == b->component_iou);
      CHECK(a->contact_gaps_px == b->contact_gaps_px);
      CHECK(a->pixel_error == b->pixel_error);
    }
  }
  CHECK(cold.view_aware.iou_median == warm.view_aware.iou_median);
  CHECK(cold.direct.pixel_error_median == warm.direct.pixel_error_median);
}

TEST_CASE("the default demo's 15 compose cases meet the compositing targets") {
  // What `scripts/demo.sh` prints and the compositing issue asks, guarded: view-aware
  // iou_median >= 0.85 and >= direct + 0.15, component_iou_median >= 0.7, contact gap <= 1 px,
  // with the paper's weights. A change to calibration, fitting, conjoin or warps that costs
  // the composites fails here, with the figures (about 7 s: the whole demo and 44 fits).
  const std::string dir = FreshDir("compose_targets_" + std::to_string(::getpid()));
  DemoOptions demo;
  demo.compose_cases = true;
  GenerateDemoDataset(demo, dir);
  const ComposeDirectoryEvaluation e = EvaluateComposeDirectory(dir, ComposeEvaluationOptions());
  MESSAGE("view-aware iou_median " << e.view_aware.iou_median << ", component "
                                  << e.view_aware.component_iou_median << ", gap "
                                  << e.view_aware.contact_gap_px_median << " px; direct "
                                  << e.direct.iou_median);
  CHECK(e.cases.size() == 15);
  for (const ComposeCaseEvaluation& c : e.cases) CHECK_MESSAGE(c.error.empty(), c.spec, ": ", c.error);
  CHECK(e.view_aware.iou_median >= 0.85);
  CHECK(e.view_aware.iou_median >= e.direct.iou_median + 0.15);
  CHECK(e.view_aware.component_iou_median >= 0.7);
  CHECK(e.view_aware.contact_gap_px_median <= 1.0);
  fs::remove_all(dir);
}

// Counts the iterations of the solves it observes; sets `cancel` at iteration `at` (-1: never).
class CancelAt : public SolverObserver {
 public:
  CancelAt(std::atomic<bool>* cancel, int at) : cancel_(cancel), at_(at) {}
  ObserverAction OnIteration(const IterationRecord&) override {
    if (iterations++ == at_) *cancel_ = true;
    return ObserverAction::kContinue;
  }
  int iterations = 0;

 private:
  std::atomic<bool>* cancel_;
  int at_;
};

TEST_CASE("cancel stops a source's calibration or fit within an iteration, keeping nothing") {
  const ComposeSpec spec = ReadComposeSpec(DemoDir() + "/chair/composites/case_02.spec.json");
  const std::string cancelled = spec.path + ": cancelled while preparing " + spec.base_path;
  // Uncancelled: how many iterations the base's calibration and fit observe.
  std::atomic<bool> never{false};
  CancelAt full_calibration(&never, -1), full_fit(&never, -1);
  ComposeOptions counted;
  counted.calibration.observers = {&full_calibration};
  counted.fit.observers = {&full_fit};
  SourceCache base_only;
  base_only.Get(spec.base_path, LoadCategorySpec("chair"), counted, spec.path, "base");
  struct Case {
    std::string name;
    int calibration_at, fit_at;  // the iteration that sets the flag; -1: never; -2: before
    // Iterations seen at most: the flag is read at each iteration (by the stop observer,
    // before the test's), so a solve stops one iteration after it is set, and each solve ends
    // with a record of its final state; a stopped calibration (unusable) may retry once.
    int max_calibration, max_fit;
  };
  for (const Case& c : {Case{"before", -2, -1, 0, 0}, Case{"calibration", 0, -1, 2 * 3, 0},
                        Case{"fit", -1, 1, full_calibration.iterations, 1 + 3}}) {
    CAPTURE(c.name);
    std::atomic<bool> cancel{c.calibration_at == -2};
    CancelAt calibration(&cancel, c.calibration_at), fit(&cancel, c.fit_at);
    ComposeOptions options;
    options.cancel = &cancel;
    options.cache_dir = FreshDir("cancel_cache_" + c.name + std::to_string(::getpid()));
    options.calibration.observers = {&calibration};
    options.fit.observers = {&fit};
    SourceCache cache;
    Composition composition;
    std::string what;
    try {
      Compose(spec, options, &cache, &composition);
    } catch (const ComposeCancelled& e) {
      what = e.what();
    }
    CHECK(what == cancelled);  // the base is prepared first
    CHECK(calibration.iterations <= c.max_calibration);
    CHECK(fit.iterations <= c.max_fit);
    CHECK(cache.size() == 0);  // nothing half-fitted kept
    CHECK(fs::is_empty(options.cache_dir));
    // The same caches, not cancelled: every source prepared, as without a cancel flag.
    cancel = false;
    Composition again;
    REQUIRE(Compose(spec, options, &cache, &again));
    SourceCache plain_cache;
    Composition plain;
    REQUIRE(Compose(spec, ComposeOptions(), &plain_cache, &plain));
    CHECK(again.composite.pixels == plain.composite.pixels);
  }
  // The fit's bound says something: uncancelled, it runs longer. (The calibration observers see
  // its final solve only, from the best of its quiet starts: short either way; a cancel during
  // the quiet starts is read when they end, at that solve's first iteration.)
  CHECK(full_fit.iterations > 1 + 3);
}

}  // namespace
}  // namespace viewaware
