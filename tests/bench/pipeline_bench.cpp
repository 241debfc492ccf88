// The speed targets of issue 3 on the default demo dataset (what `viewaware demo --out DIR`
// writes: DemoOptions(), 132 images of the five categories), generated once into a mkdtemp
// folder under /tmp and removed at the end. Figures are printed, never asserted.
//
// The per-image path is `viewaware fit` / `viewaware evaluate` (EvaluateAnnotation):
// Calibrate (CalibrationInputOf the object) with default CalibrationOptions (source = the
// annotation), then, when it succeeds, FitProxies with default ProxyFitOptions (spec and
// source set, initial cuboids computed inside) and the calibrated camera. Single-threaded,
// as `viewaware evaluate`: EvaluateDirectory loops over the images and both solvers run
// Ceres on one thread (LP_NUM_THREADS only sets llvmpipe's threads: nothing here renders).
//
//   BM_Calibrate/all           calibration, target <= 5 ms per image: an iteration calibrates
//                              every image; per_image = time / 132
//   BM_Calibrate/chair         the same over the 42 chairs
//   BM_CalibrateAndFit/all     the dataset, target <= 10 s on 2 cores: an iteration
//                              calibrates and fits every (already loaded) image; per_image too
//   BM_CalibrateAndFit/chair   the same over the chairs: minus BM_Calibrate/chair, the chair
//                              fit (target <= 20 ms) with the calibrated camera
//   BM_LoadDataset             LoadImageObject of every annotation (LabelMe JSON, PNG decode,
//                              masks, inpainting, contacts), outside the timed region above
// The chair fit alone, initial cuboids included, with the true camera, is
// BM_InitialCuboidsAndFit in proxy_fit_bench.cpp. After the benchmarks one line per set
// says how many images calibrated and how many fits are usable.
//
// Run:
//   LP_NUM_THREADS=2 build/tests/bench/pipeline_bench --benchmark_repetitions=3
//   build/tests/bench/proxy_fit_bench --benchmark_filter=BM_InitialCuboidsAndFit
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "viewaware/calibration.h"
#include "viewaware/demo.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"

namespace {

using namespace viewaware;

struct DemoImage {
  std::string category;
  std::string path;  // the LabelMe annotation
  const CategorySpec* spec = nullptr;
  ImageObject object;  // loaded once; FitProxies only overwrites the proxies
};

struct DemoDataset {
  std::string dir;
  std::map<std::string, CategorySpec> specs;
  std::vector<DemoImage> images;
  double generate_s = 0.0;
};

DemoDataset& Dataset() {
  static DemoDataset dataset;
  return dataset;
}

void GenerateDataset() {
  DemoDataset& d = Dataset();
  char dir[] = "/tmp/viewaware_pipeline_bench_XXXXXX";
  if (mkdtemp(dir) == nullptr) {
    std::perror("mkdtemp");
    std::exit(1);
  }
  d.dir = dir;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<DemoFileSummary> files = GenerateDemoDataset(DemoOptions(), d.dir);
  d.generate_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  d.images.reserve(files.size());
  for (const DemoFileSummary& file : files) {
    DemoImage image;
    image.category = file.category;
    image.path = d.dir + "/" + file.category + "/" + file.stem + ".json";
    if (!d.specs.count(file.category)) d.specs[file.category] = ResolveCategory(image.path, "");
    image.spec = &d.specs[file.category];
    image.object = LoadImageObject(image.path, *image.spec, SceneOptions(), nullptr);
    d.images.push_back(std::move(image));
  }
}

// The images of one category, or all of them for "".
std::vector<DemoImage*> Select(const std::string& category) {
  std::vector<DemoImage*> selected;
  for (DemoImage& image : Dataset().images) {
    if (category.empty() || image.category == category) selected.push_back(&image);
  }
  return selected;
}

bool CalibrateImage(const DemoImage& image, CalibrationSummary* calibrated) {
  CalibrationOptions calibration;
  calibration.source = image.path;
  return Calibrate(calibration, CalibrationInputOf(image.object), calibrated);
}

struct Outcome {
  bool calibrated = false, fitted = false;
};

Outcome CalibrateAndFit(DemoImage* image) {
  Outcome outcome;
  CalibrationSummary calibrated;
  outcome.calibrated = CalibrateImage(*image, &calibrated);
  if (!outcome.calibrated) return outcome;
  image->object.camera = calibrated.camera;
  ProxyFitOptions fit;
  fit.spec = image->spec;
  fit.source = image->path;
  ProxyFitSummary summary;
  outcome.fitted = FitProxies(fit, calibrated.camera, &image->object, &summary);
  benchmark::DoNotOptimize(summary.after.fit);
  return outcome;
}

// per_image: the iteration time divided by the images of the set (seconds, SI-prefixed).
void SetPerImage(benchmark::State& state, size_t images) {
  state.counters["per_image"] = benchmark::Counter(
      static_cast<double>(images),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Calibrate(benchmark::State& state, const std::string& category) {
  const std::vector<DemoImage*> images = Select(category);
  for (auto _ : state) {
    for (const DemoImage* image : images) {
      CalibrationSummary calibrated;
      CalibrateImage(*image, &calibrated);
      benchmark::DoNotOptimize(calibrated.camera.focal);
    }
  }
  SetPerImage(state, images.size());
}
BENCHMARK_CAPTURE(BM_Calibrate, all, std::string())->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Calibrate, chair, std::string("chair"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_CalibrateAndFit(benchmark::State& state, const std::string& category) {
  const std::vector<DemoImage*> images = Select(category);
  for (auto _ : state) {
    for (DemoImage* image : images) CalibrateAndFit(image);
  }
  SetPerImage(state, images.size());
}
BENCHMARK_CAPTURE(BM_CalibrateAndFit, all, std::string())
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_CalibrateAndFit, chair, std::string("chair"))
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_LoadDataset(benchmark::State& state) {
  const std::vector<DemoImage*> images = Select("");
  for (auto _ : state) {
    for (const DemoImage* image : images) {
      const ImageObject object = LoadImageObject(image->path, *image->spec, SceneOptions(), nullptr);
      benchmark::DoNotOptimize(object.components.data());
    }
  }
  SetPerImage(state, images.size());
}
BENCHMARK(BM_LoadDataset)->Unit(benchmark::kMillisecond)->UseRealTime();

// How many images of a set calibrate and how many fits are usable (what the timings covered).
void PrintOutcomes(const std::string& category) {
  const std::vector<DemoImage*> images = Select(category);
  int calibrated = 0, fitted = 0;
  for (DemoImage* image : images) {
    const Outcome outcome = CalibrateAndFit(image);
    calibrated += outcome.calibrated ? 1 : 0;
    fitted += outcome.fitted ? 1 : 0;
  }
  std::printf("pipeline %-6s: %zu images, %d calibrated, %d fitted (usable)\n",
              category.empty() ? "all" : category.c_str(), images.size(), calibrated, fitted);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  GenerateDataset();  // generate and load the dataset before timing anything
  std::printf("pipeline: generated %zu demo images (%zu categories) into %s in %.1f s\n",
              Dataset().images.size(), Dataset().specs.size(), Dataset().dir.c_str(),
              Dataset().generate_s);
  std::fflush(stdout);
  benchmark::RunSpecifiedBenchmarks();
  PrintOutcomes("");
  PrintOutcomes("chair");
  benchmark::Shutdown();
  std::filesystem::remove_all(Dataset().dir);
  return 0;
}
