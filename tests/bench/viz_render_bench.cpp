// viz rendering benchmarks (printed, never asserted):
//  - one offscreen 1280x800 frame: the 3D view with 50 cuboids plus a line plot of 10 000
//    points, on osmesa and on egl;
//  - a line plot of 100 000 points, min/max-decimated versus drawing every point, with the
//    ratio printed at the end.
// Run: build/tests/bench/viz_render_bench   (LP_NUM_THREADS defaults to 2 here)
#include <benchmark/benchmark.h>
#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "../viz/chair_fixture.h"
#include "viewaware/viz/plot.h"

namespace viewaware::viz {
namespace {

Scene3d FiftyCuboids() {
  Scene3d scene;
  for (int i = 0; i < 50; ++i) {
    const double x = (i % 10) * 0.3 - 1.35, y = (i / 10) * 0.3 - 0.6;
    scene.cuboids.push_back({testing::Box(x, y, 0.1 + 0.02 * (i % 7), 0.2, 0.2, 0.2 + 0.04 * (i % 7)),
                             ColorForName("part" + std::to_string(i % 6)),
                             i % 5 == 0 ? CuboidStyle::kGhost : CuboidStyle::kSolidWireframe});
  }
  return scene;
}

std::vector<double> Wiggle(int count) {
  std::vector<double> ys(count);
  for (int i = 0; i < count; ++i) ys[i] = 1e3 * std::exp(-i * 5.0 / count) * (1.2 + std::sin(i * 0.7));
  return ys;
}

// Renders a frame like the workbench's: the 3D view on top, the plot below.
void DrawFrame(testing::Rig* rig, Scene3dRenderer* renderer, const Scene3d& scene,
               OrbitCamera* camera, const std::vector<PlotSeries>& series,
               const LinePlotOptions& options, LinePlotState* state, int* cursor) {
  const float clear[4] = {0.1f, 0.1f, 0.1f, 1.0f};
  rig->context->BeginFrame(clear);
  rig->imgui->BeginFrame(rig->context->width(), rig->context->height());
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(rig->context->width()),
                                  static_cast<float>(rig->context->height())));
  ImGui::Begin("bench", nullptr, ImGuiWindowFlags_NoDecoration);
  if (renderer != nullptr) Scene3dWidget("3d", renderer, scene, camera, ImVec2(-1.0f, 480.0f));
  LinePlot("plot", series, options, state, cursor);
  ImGui::End();
  rig->imgui->EndFrame();
  rig->context->EndFrame();
}

void BM_Frame3dAndPlot(benchmark::State& state, const std::string& backend) {
  testing::Rig rig;
  std::string why;
  if (!rig.Open(backend, 1280, 800, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  Scene3dRenderer renderer;
  const Scene3d scene = FiftyCuboids();
  OrbitCamera camera;
  camera.distance = 4.0;
  const std::vector<double> ys = Wiggle(10000);
  const std::vector<PlotSeries> series = {{"cost", nullptr, ys.data(), 10000, 0, nullptr}};
  LinePlotOptions options;
  options.size = ImVec2(-1.0f, -1.0f);
  options.y_scale = AxisScale::kLog10;
  LinePlotState plot_state;
  int cursor = 5000;
  for (auto _ : state) {
    DrawFrame(&rig, &renderer, scene, &camera, series, options, &plot_state, &cursor);
  }
  state.SetLabel(rig.context->RendererString());
}

void BM_Plot100k(benchmark::State& state, bool decimate) {
  testing::Rig rig;
  std::string why;
  if (!rig.Open("osmesa", 1280, 800, &why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  const std::vector<double> ys = Wiggle(100000);
  const std::vector<PlotSeries> series = {{"cost", nullptr, ys.data(), 100000, 0, nullptr}};
  LinePlotOptions options;
  options.size = ImVec2(-1.0f, -1.0f);
  options.decimate = decimate;
  LinePlotState plot_state;
  int cursor = 0;
  for (auto _ : state) {
    DrawFrame(&rig, nullptr, Scene3d{}, nullptr, series, options, &plot_state, &cursor);
  }
  state.counters["vertices"] = plot_state.drawn_points;
}

// Keeps the times so the decimation ratio can be printed after the table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) times_[run.benchmark_name()] = run.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void PrintRatios() const {
    const auto find = [&](const std::string& prefix) {
      for (const auto& [name, time] : times_) {
        if (name.rfind(prefix, 0) == 0) return time;
      }
      return 0.0;
    };
    const double every = find("BM_Plot100k/every_point"), decimated = find("BM_Plot100k/decimated");
    if (every > 0.0 && decimated > 0.0) {
      std::printf("\nplot of 100 000 points: every point / decimated = %.1fx\n", every / decimated);
    }
    const double osmesa = find("BM_Frame3dAndPlot/osmesa"), egl = find("BM_Frame3dAndPlot/egl");
    if (osmesa > 0.0 && egl > 0.0) {
      std::printf("3D view (50 cuboids) + plot (10 000 points) at 1280x800: osmesa / egl = %.2f\n",
                  osmesa / egl);
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace
}  // namespace viewaware::viz

int main(int argc, char** argv) {
  using namespace viewaware::viz;
  setenv("LP_NUM_THREADS", "2", 0);
  benchmark::RegisterBenchmark("BM_Frame3dAndPlot/osmesa", BM_Frame3dAndPlot, "osmesa")
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("BM_Frame3dAndPlot/egl", BM_Frame3dAndPlot, "egl")
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("BM_Plot100k/decimated", BM_Plot100k, true)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("BM_Plot100k/every_point", BM_Plot100k, false)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintRatios();
  benchmark::Shutdown();
  return 0;
}
