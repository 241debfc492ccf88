// Dense polygons (issue 12, part 1): time against the number of points N of one polygon, for
// each step that touches it. The annotation is a demo chair (generated once into a mkdtemp
// folder under /tmp, removed at the end) whose seat polygon is replaced by an ellipse of N
// points inscribed in the seat's bounding box, as a mask tracer would outline it.
//
//   BM_ApproximatePolygon/N    convex hull + greedy hexagon of the N-point ellipse alone
//   BM_ParseLabelMe/N          the LabelMe JSON text of the chair -> LabelMeDocument
//   BM_BuildImageObject/N      masks (rasterising), occlusion, colours, contact graph
//   BM_Fit/N                   what `viewaware fit` runs after loading: Calibrate(CalibrationInputOf(object))
//                              (its silhouette rounds approximate every polygon), then
//                              FitProxies; ApproximatePolygon computes each component's outline
//                              once (its cache of dense results) as in one process
// N = 1e3, 1e4, 1e5, 6e5 (the file), 1e6. Time grows as N log N at most.
//
// Run: build/tests/bench/dense_polygon_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "core/hexagon.h"
#include "viewaware/calibration.h"
#include "viewaware/demo.h"
#include "viewaware/file_io.h"
#include "viewaware/labelme.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"

namespace {

using namespace viewaware;

struct Chair {
  std::string dir, path;  // the demo folder, the original chair annotation
  CategorySpec spec;
  Image image;
  std::map<int, std::string> text;  // LabelMe text with the seat replaced, per N
};

Chair& TheChair() {
  static Chair chair = [] {
    Chair c;
    char dir[] = "/tmp/viewaware_dense_polygon_bench_XXXXXX";
    if (mkdtemp(dir) == nullptr) {
      std::perror("mkdtemp");
      std::exit(1);
    }
    c.dir = dir;
    DemoOptions options;
    options.category = "chair";
    options.count = 1;
    GenerateDemoDataset(options, c.dir);
    c.path = c.dir + "/chair/chair_01.json";
    c.spec = ResolveCategory(c.path, "");
    c.image = LoadLabelMeImage(ReadLabelMe(c.path));
    return c;
  }();
  return chair;
}

Polygon2d Ellipse(const Polygon2d& around, int count) {
  Eigen::Vector2d low = around.front(), high = around.front();
  for (const Eigen::Vector2d& p : around) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const Eigen::Vector2d centre = 0.5 * (low + high), radius = 0.5 * (high - low);
  Polygon2d points;
  for (int i = 0; i < count; ++i) {
    const double a = 2.0 * M_PI * i / count;
    points.push_back({centre.x() + radius.x() * std::cos(a), centre.y() + radius.y() * std::sin(a)});
  }
  return points;
}

const std::string& DenseText(int count) {
  Chair& chair = TheChair();
  std::string& text = chair.text[count];
  if (text.empty()) {
    LabelMeDocument document = ReadLabelMe(chair.path);
    for (LabelMeShape& shape : document.shapes) {
      if (shape.label == "seat") shape.points = Ellipse(shape.points, count);
    }
    text = LabelMeToJson(document);
  }
  return text;
}

LabelMeDocument DenseDocument(int count) {
  return ParseLabelMe(DenseText(count), TheChair().path);
}

void BM_ApproximatePolygon(benchmark::State& state) {
  const LabelMeDocument document = DenseDocument(static_cast<int>(state.range(0)));
  Polygon2d seat;
  for (const LabelMeShape& shape : document.shapes) {
    if (shape.label == "seat") seat = shape.points;
  }
  // ApproximatePolygon keeps its last dense results: each iteration moves the seat by a
  // nanopixel so that it computes as in a fresh process.
  for (auto _ : state) {
    for (Eigen::Vector2d& p : seat) p.x() += 1e-9;
    benchmark::DoNotOptimize(internal::ApproximatePolygon(seat, 6));
  }
}

void BM_ParseLabelMe(benchmark::State& state) {
  const std::string& text = DenseText(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(ParseLabelMe(text, "chair.json"));
  state.counters["MB"] = text.size() / 1e6;
}

void BM_BuildImageObject(benchmark::State& state) {
  const LabelMeDocument document = DenseDocument(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        BuildImageObject(document, TheChair().image, TheChair().spec, SceneOptions(), nullptr));
  }
}

void BM_Fit(benchmark::State& state) {
  const LabelMeDocument document = DenseDocument(static_cast<int>(state.range(0)));
  ImageObject object =
      BuildImageObject(document, TheChair().image, TheChair().spec, SceneOptions(), nullptr);
  for (auto _ : state) {
    state.PauseTiming();  // a new seat outline (see BM_ApproximatePolygon)
    for (Component& component : object.components) {
      for (Eigen::Vector2d& p : component.silhouette) p.x() += 1e-9;
    }
    state.ResumeTiming();
    CalibrationOptions calibration;
    CalibrationSummary calibrated;
    if (!Calibrate(calibration, CalibrationInputOf(object), &calibrated)) {
      state.SkipWithError("calibration failed");
      break;
    }
    ProxyFitOptions fit;
    fit.spec = &TheChair().spec;
    ProxyFitSummary summary;
    FitProxies(fit, calibrated.camera, &object, &summary);
    benchmark::DoNotOptimize(summary.after.fit);
  }
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (const int n : {1000, 10000, 100000, 600000, 1000000}) b->Arg(n);
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_ApproximatePolygon)->Apply(Sizes);
BENCHMARK(BM_ParseLabelMe)->Apply(Sizes);
BENCHMARK(BM_BuildImageObject)->Apply(Sizes);
BENCHMARK(BM_Fit)->Apply(Sizes);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  if (!TheChair().dir.empty()) std::filesystem::remove_all(TheChair().dir, ec);
  return 0;
}
