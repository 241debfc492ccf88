// Image object synthesis (§4), issue 11's targets on this machine (2 cores):
//   BM_Train/K           the BIC structure search with MAP-EM per candidate (features given),
//                        on the 42 demo chairs (K = 42: target <= 1 s) and on them
//                        replicated with jitter (K = 420, 4200: the cost should be linear in K)
//   BM_ExtractFeatures   the features of the 42 fitted chairs (mean shift, PDM, D_l)
//   BM_Enumerate         the DFS enumeration on the 42-chair model, V enumerated
//                        (target <= 0.2 s)
// The chairs (`viewaware demo`, calibration + cuboid fit) are prepared once, outside the
// timings. The counters report the chosen structure and the sets found.
// Run: build/tests/bench/synthesis_bench
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "viewaware/demo.h"
#include "viewaware/synthesis.h"

namespace {

using namespace viewaware;

const std::vector<ImageObject>& Chairs() {
  static const std::vector<ImageObject> chairs = [] {
    const std::string dir = (std::filesystem::temp_directory_path() / "viewaware_synthesis_bench").string();
    DemoOptions options;
    options.category = "chair";  // 42 images (Table 2)
    GenerateDemoDataset(options, dir);
    return LoadTrainingObjects(dir + "/chair", "", 4, nullptr);
  }();
  return chairs;
}

const TrainingSet& ChairFeatures() {
  static const TrainingSet data = ExtractFeatures(FeatureOptions(), LoadCategorySpec("chair"), Chairs());
  return data;
}

// The chairs' features `copies` times, every geometry entry jittered by 5 % of its spread.
TrainingSet Replicated(int copies) {
  const TrainingSet& base = ChairFeatures();
  TrainingSet data = base;
  data.observations.clear();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> jitter(0.0, 0.05);
  for (int c = 0; c < copies; ++c) {
    for (Observation o : base.observations) {
      o.source += "#" + std::to_string(c);
      for (TypeObservation& t : o.types) {
        for (int i = 0; i < t.geometry.size(); ++i) {
          if (c > 0) t.geometry[i] += jitter(rng) * (1.0 + std::abs(t.geometry[i]));
        }
      }
      data.observations.push_back(o);
    }
  }
  return data;
}

void BM_Train(benchmark::State& state) {
  const TrainingSet data = Replicated(static_cast<int>(state.range(0)) / 42);
  StructureSearchSummary summary;
  BnModel model;
  for (auto _ : state) {
    SearchStructure(StructureSearchOptions(), data, &model, &summary);
    benchmark::DoNotOptimize(model.p_r.data());
  }
  state.counters["K"] = static_cast<double>(data.observations.size());
  state.counters["R"] = model.structure.r;
  int styles = 0;
  for (int s : model.structure.s) styles += s;
  state.counters["sum_S"] = styles;
  state.counters["candidates"] = static_cast<double>(summary.candidates.size());
  int iterations = 0;  // of the best restarts
  for (const StructureCandidate& c : summary.candidates) iterations += c.solve.iterations;
  state.counters["em_iterations"] = iterations;
  state.counters["viewpoints"] = data.viewpoints;
}
BENCHMARK(BM_Train)->Arg(42)->Arg(420)->Arg(4200)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ExtractFeatures(benchmark::State& state) {
  const CategorySpec spec = LoadCategorySpec("chair");
  Chairs();
  for (auto _ : state) benchmark::DoNotOptimize(ExtractFeatures(FeatureOptions(), spec, Chairs()).viewpoints);
}
BENCHMARK(BM_ExtractFeatures)->Unit(benchmark::kMillisecond);

void BM_Enumerate(benchmark::State& state) {
  const TrainingSet& data = ChairFeatures();
  BnModel model;
  StructureSearchSummary summary;
  SearchStructure(StructureSearchOptions(), data, &model, &summary);
  EnumerationSummary enumeration;
  size_t sets = 0, fresh = 0;
  for (auto _ : state) {
    const std::vector<ComponentSet> found = EnumerateComponentSets(EnumerationOptions(), model, data, &enumeration);
    sets = found.size();
    fresh = static_cast<size_t>(std::count_if(found.begin(), found.end(), [](const ComponentSet& s) { return s.is_new; }));
  }
  state.counters["sets"] = static_cast<double>(sets);
  state.counters["new"] = static_cast<double>(fresh);
  state.counters["leaves"] = static_cast<double>(enumeration.leaves);
  state.counters["truncated"] = enumeration.truncated ? 1 : 0;
}
BENCHMARK(BM_Enumerate)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
