// The annotation assistance on a click (viewaware/assist.h): GrabCut of one part from its box,
// and line detection + grouping by vanishing point, on a 640x480 demo chair and on the same
// chair rendered at 3200x2400 (where both work downscaled). Target: a few hundred ms each.
// Figures are printed, never asserted.
#include <filesystem>
#include <string>
#include <vector>

#include "demo/assist_measure.h"
#include <benchmark/benchmark.h>

namespace {

using namespace viewaware;

struct Photo {
  assist_measure::DemoView view;
  std::vector<LineSegment> segments;
};

// The first demo chair at width x height, with its detected segments.
const Photo& Chair(int width) {
  static std::vector<std::pair<int, Photo>> photos;
  for (const auto& [w, photo] : photos) {
    if (w == width) return photo;
  }
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("viewaware_assist_bench_" + std::to_string(width)))
          .string();
  DemoOptions options;
  options.category = "chair";
  options.count = 1;
  options.width = width;
  options.height = width * 3 / 4;
  const DemoFileSummary file = GenerateDemoDataset(options, dir).at(0);
  const std::string stem = dir + "/chair/" + file.stem;
  Photo photo;
  SceneOptions scene;
  scene.build_colors = false;
  photo.view.object =
      LoadImageObject(stem + ".json", ResolveCategory(stem + ".json", ""), scene, nullptr);
  photo.view.image = ReadImage(stem + ".png");
  photo.segments = DetectLineSegments(photo.view.image);
  photos.emplace_back(width, std::move(photo));
  return photos.back().second;
}

// range(0): image width; range(1): the component (0 = the first in paint order).
void BM_OutlinePart(benchmark::State& state) {
  const Photo& photo = Chair(static_cast<int>(state.range(0)));
  const Component& part = photo.view.object.components.at(state.range(1));
  const Eigen::AlignedBox2d box = assist_measure::BoxAround(part.silhouette, 4.0);
  state.SetLabel(part.name() + ", box " + std::to_string(static_cast<int>(box.sizes().x())) + "x" +
                 std::to_string(static_cast<int>(box.sizes().y())));
  for (auto _ : state) benchmark::DoNotOptimize(OutlinePart(photo.view.image, box).polygon);
}
BENCHMARK(BM_OutlinePart)->ArgsProduct({{640, 3200}, {0, 4, 5}})->Unit(benchmark::kMillisecond);

void BM_DetectLineSegments(benchmark::State& state) {
  const Photo& photo = Chair(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(DetectLineSegments(photo.view.image));
}
BENCHMARK(BM_DetectLineSegments)->Arg(640)->Arg(3200)->Unit(benchmark::kMillisecond);

void BM_GroupByVanishingPoint(benchmark::State& state) {
  const Photo& photo = Chair(static_cast<int>(state.range(0)));
  state.SetLabel(std::to_string(photo.segments.size()) + " segments");
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        GroupByVanishingPoint(photo.segments, photo.view.image.width, photo.view.image.height));
  }
}
BENCHMARK(BM_GroupByVanishingPoint)->Arg(640)->Arg(3200)->Unit(benchmark::kMillisecond);

// What a click costs: detection and grouping together.
void BM_LinesAndVanishingPoints(benchmark::State& state) {
  const Photo& photo = Chair(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const std::vector<LineSegment> segments = DetectLineSegments(photo.view.image);
    benchmark::DoNotOptimize(
        GroupByVanishingPoint(segments, photo.view.image.width, photo.view.image.height));
  }
}
BENCHMARK(BM_LinesAndVanishingPoints)->Arg(640)->Arg(3200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
