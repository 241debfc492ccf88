// The structure-aware fit of a demo chair: without observers, and with a TraceRecorder (the
// instrumentation's overhead, target < 10 %). Figures are printed, never asserted.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "proxies/proxy_init.h"
#include "viewaware/calibration.h"
#include "viewaware/demo.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"
#include "viewaware/trace.h"

namespace {

using namespace viewaware;

// The first image of a one-image demo of `category`: its spec, object and true camera.
struct DemoImage {
  CategorySpec spec;
  ImageObject object;
  Camera camera;
};

DemoImage FirstDemoImage(const std::string& category) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "viewaware_proxy_fit_bench").string();
  DemoOptions options;
  options.category = category;
  options.count = 1;
  const auto files = GenerateDemoDataset(options, dir);
  const std::string stem = dir + "/" + category + "/" + files.at(0).stem;
  DemoImage image;
  image.spec = ResolveCategory(stem + ".json", "");
  image.object = LoadImageObject(stem + ".json", image.spec, SceneOptions(), nullptr);
  image.camera = ReadDemoTruth(stem + ".truth.json").camera;
  return image;
}

struct DemoChair : DemoImage {
  std::vector<Cuboid> initial;
};

const DemoChair& Chair() {
  static const DemoChair chair = [] {
    DemoChair c;
    static_cast<DemoImage&>(c) = FirstDemoImage("chair");
    std::vector<ProxyInit> init;
    std::string why;
    if (!internal::InitialCuboids(ProxyInitOptions(), c.camera, c.spec, c.object, &init, &why)) {
      std::fprintf(stderr, "%s\n", why.c_str());
    }
    for (const ProxyInit& box : init) c.initial.push_back(box.cuboid);
    return c;
  }();
  return chair;
}

void Fit(bool record) {
  const DemoChair& chair = Chair();
  ImageObject object = chair.object;
  ProxyFitOptions options;
  options.spec = &chair.spec;
  options.initial = &chair.initial;
  TraceRecorder recorder;
  if (record) options.observers = {&recorder};
  ProxyFitSummary summary;
  FitProxies(options, chair.camera, &object, &summary);
  benchmark::DoNotOptimize(summary.after.fit);
}

void BM_FitProxies_NoObserver(benchmark::State& state) {
  for (auto _ : state) Fit(false);
}
BENCHMARK(BM_FitProxies_NoObserver)->Unit(benchmark::kMicrosecond);

void BM_FitProxies_TraceRecorder(benchmark::State& state) {
  for (auto _ : state) Fit(true);
}
BENCHMARK(BM_FitProxies_TraceRecorder)->Unit(benchmark::kMicrosecond);

void BM_InitialCuboidsAndFit(benchmark::State& state) {
  const DemoChair& chair = Chair();
  for (auto _ : state) {
    ImageObject object = chair.object;
    ProxyFitOptions options;
    options.spec = &chair.spec;
    ProxyFitSummary summary;
    FitProxies(options, chair.camera, &object, &summary);
    benchmark::DoNotOptimize(summary.after.fit);
  }
}
BENCHMARK(BM_InitialCuboidsAndFit)->Unit(benchmark::kMicrosecond);

// The initial cuboids of a demo lamp (a round base and shade, a thin pole): with the spec's
// round solids, and with every type a box (the lift alone, before §3.2's fit). Their ratio is
// the round solids' cost.
struct DemoLamp : DemoImage {
  CategorySpec boxes_only;
};

const DemoLamp& Lamp() {
  static const DemoLamp lamp = [] {
    DemoLamp l;
    static_cast<DemoImage&>(l) = FirstDemoImage("lamp");
    l.boxes_only = l.spec;
    for (ComponentType& type : l.boxes_only.types) type.round.clear();
    return l;
  }();
  return lamp;
}

void BM_InitialCuboids_Lamp(benchmark::State& state) {
  const DemoLamp& lamp = Lamp();
  const CategorySpec& spec = state.range(0) ? lamp.spec : lamp.boxes_only;
  int round = 0;
  for (auto _ : state) {
    std::vector<ProxyInit> init;
    std::string why;
    internal::InitialCuboids(ProxyInitOptions(), lamp.camera, spec, lamp.object, &init, &why);
    round = static_cast<int>(std::count_if(init.begin(), init.end(), [](const ProxyInit& i) {
      return i.shape != ProxyShape::kBox;
    }));
    benchmark::DoNotOptimize(init.data());
  }
  state.counters["round_parts"] = round;
}
BENCHMARK(BM_InitialCuboids_Lamp)->ArgName("round")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

double SecondsPerFit(bool record, int repeats) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < repeats; ++i) Fit(record);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
         repeats;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  Chair();  // generate and load the demo chair and lamp before timing anything
  Lamp();
  benchmark::RunSpecifiedBenchmarks();
  // Interleaved rounds, alternating which variant goes first (the first of a pair runs on a
  // colder cache), then the median of the per-round ratios: robust on a loaded machine.
  // Instruction counts (valgrind --tool=callgrind) are the steadier figure: see
  // fit_observer_bench.cpp.
  std::vector<double> plain, recorded, ratios;
  for (int round = 0; round < 21; ++round) {
    const bool plain_first = round % 2 == 0;
    const double first = SecondsPerFit(!plain_first, 20);
    const double second = SecondsPerFit(plain_first, 20);
    plain.push_back(plain_first ? first : second);
    recorded.push_back(plain_first ? second : first);
    ratios.push_back(recorded.back() / plain.back());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("proxy_fit: median %.1f us per fit without observers, %.1f us with a "
              "TraceRecorder; median per-round ratio %.3f (overhead %.1f %%)\n",
              1e6 * median(plain), 1e6 * median(recorded), median(ratios),
              100.0 * (median(ratios) - 1.0));
  benchmark::Shutdown();
  return 0;
}
