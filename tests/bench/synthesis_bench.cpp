// Image object synthesis (§4), issue 11's targets on this machine (2 cores):
//   BM_Train/K           the BIC structure search with MAP-EM per candidate (features given):
//                        K = 42 are the demo chairs (target <= 1 s); K = 420, 4200 are
//                        drawn from the network learnt on them (ancestral sampling, each
//                        drawn component missing the PDM entries a real one of its viewpoint
//                        misses), so the structure to find stays the same as K grows.
//                        em_iterations: E-steps of every restart of every candidate. EM on an
//                        over-parameterised candidate crawls at a rate that tends to 1 as K
//                        grows; such candidates are abandoned once they cannot beat the
//                        current J (EmOptions::target_bic), else these grew with K.
//   BM_TrainSampled/42   the search on 42 observations drawn like those of BM_Train/420:
//                        the like-for-like small point of the scaling (sampled data are less
//                        separated than the real chairs, and EM needs more iterations on them).
//   BM_FitBn/K           one MAP-EM (restarts included) at the structure chosen on the 42
//                        chairs, on the same data: the cost per candidate, which must be
//                        linear in K (the counter us_per_obs_iteration stays flat).
//   BM_TrainReplicated/K the search on the 42 chairs copied K/42 times, each copy's
//                        geometry jittered by 5 % of its spread. Not a scaling figure: every
//                        copy is new structure to BIC (the likelihood grows with K, the
//                        penalty with ln K), so it finds more styles and tries more
//                        candidates; it shows what happens to a search fed near-duplicates.
//   BM_ExtractFeatures   the features of the 42 fitted chairs (mean shift, PDM, D_l)
//   BM_Enumerate/M       the DFS enumeration on the 42-chair model at the paper's threshold
//                        1e-10, V enumerated, the M most probable sets kept (target <= 0.2 s)
// The chairs (`viewaware demo`, calibration + cuboid fit) are prepared once, outside the
// timings. The counters report the chosen structure and the sets found.
// Run: build/tests/bench/synthesis_bench
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "solver/synthesis/synthesis_test_data.h"  // testing::SampleTrainingSet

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
    return LoadTrainingObjects(dir + "/chair", {}, nullptr);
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

struct ChairNetwork {
  BnModel model;
  StructureSearchSummary summary;
};

const ChairNetwork& LearntOnChairs() {
  static const ChairNetwork network = [] {
    ChairNetwork n;
    SearchStructure(StructureSearchOptions(), ChairFeatures(), &n.model, &n.summary);
    return n;
  }();
  return network;
}

// K = 42 and `real`: the chairs themselves. Else K observations sampled from the network
// learnt on them; each sampled component takes the missing (NaN) pattern of a real component of its
// type and viewpoint, as the features of a real image would have.
TrainingSet SampledChairs(int K, bool real = true) {
  const TrainingSet& chairs = ChairFeatures();
  if (real && K == static_cast<int>(chairs.observations.size())) return chairs;
  TrainingSet data = testing::SampleTrainingSet(LearntOnChairs().model, K, 11);
  data.category = chairs.category;
  std::mt19937_64 rng(13);
  for (Observation& o : data.observations) {
    for (size_t l = 0; l < o.types.size(); ++l) {
      TypeObservation& t = o.types[l];
      if (t.count == 0) continue;
      std::vector<const Eigen::VectorXd*> like;  // real components of this type and viewpoint
      for (const Observation& real : chairs.observations) {
        if (real.viewpoint == o.viewpoint && real.types[l].count > 0) like.push_back(&real.types[l].geometry);
      }
      if (like.empty()) continue;
      const Eigen::VectorXd& pattern = *like[std::uniform_int_distribution<size_t>(0, like.size() - 1)(rng)];
      for (int i = 0; i < t.geometry.size(); ++i) {
        if (std::isnan(pattern[i])) t.geometry[i] = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  return data;
}

void ReportSearch(const TrainingSet& data, const BnModel& model, const StructureSearchSummary& summary,
                  benchmark::State* state) {
  state->counters["K"] = static_cast<double>(data.observations.size());
  state->counters["R"] = model.structure.r;
  int styles = 0;
  for (int s : model.structure.s) styles += s;
  state->counters["sum_S"] = styles;
  state->counters["candidates"] = static_cast<double>(summary.candidates.size());
  int iterations = 0;  // E-steps of every restart of every candidate
  for (const StructureCandidate& c : summary.candidates) iterations += c.iterations_all_restarts;
  state->counters["em_iterations"] = iterations;
  state->counters["viewpoints"] = data.viewpoints;
}

void RunSearch(const TrainingSet& data, benchmark::State& state) {
  StructureSearchSummary summary;
  BnModel model;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    SearchStructure(StructureSearchOptions(), data, &model, &summary);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    benchmark::DoNotOptimize(model.p_r.data());
  }
  ReportSearch(data, model, summary, &state);
  // Wall time per E-step and observation (two threads fit the candidates: about half the
  // single-thread figure of BM_FitBn when both cores are free).
  state.counters["us_per_obs_iteration"] =
      1e6 * seconds / (static_cast<double>(data.observations.size()) * std::max(1.0, state.counters["em_iterations"].value));
}

void BM_Train(benchmark::State& state) { RunSearch(SampledChairs(static_cast<int>(state.range(0))), state); }
BENCHMARK(BM_Train)->Arg(42)->Arg(420)->Arg(4200)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_TrainSampled(benchmark::State& state) { RunSearch(SampledChairs(static_cast<int>(state.range(0)), false), state); }
BENCHMARK(BM_TrainSampled)->Arg(42)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_FitBn(benchmark::State& state) {
  const TrainingSet data = SampledChairs(static_cast<int>(state.range(0)));
  const EmOptions options;
  BnModel model;
  EmSummary summary;
  int iterations = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    FitBn(options, data, LearntOnChairs().model.structure, &model, &summary);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    iterations += summary.iterations_all_restarts;
  }
  const double K = static_cast<double>(data.observations.size());
  state.counters["K"] = K;
  state.counters["em_iterations"] = iterations / static_cast<double>(state.iterations());
  // Wall time per E-step (every restart's) and observation: flat when the cost is linear in K.
  state.counters["us_per_obs_iteration"] = 1e6 * seconds / (K * std::max(1, iterations));
}
BENCHMARK(BM_FitBn)->Arg(42)->Arg(420)->Arg(4200)->Unit(benchmark::kMillisecond);

void BM_TrainReplicated(benchmark::State& state) { RunSearch(Replicated(static_cast<int>(state.range(0)) / 42), state); }
BENCHMARK(BM_TrainReplicated)->Arg(420)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ExtractFeatures(benchmark::State& state) {
  const CategorySpec spec = LoadCategorySpec("chair");
  Chairs();
  for (auto _ : state) benchmark::DoNotOptimize(ExtractFeatures(FeatureOptions(), spec, Chairs()).viewpoints);
}
BENCHMARK(BM_ExtractFeatures)->Unit(benchmark::kMillisecond);

// Arg: max_sets (the default 100 000, and the 1 000 a batch of a few hundred needs).
void BM_Enumerate(benchmark::State& state) {
  const TrainingSet& data = ChairFeatures();
  const BnModel& model = LearntOnChairs().model;
  EnumerationOptions options;
  options.max_sets = static_cast<int>(state.range(0));
  EnumerationSummary enumeration;
  size_t sets = 0, fresh = 0;
  for (auto _ : state) {
    const std::vector<ComponentSet> found = EnumerateComponentSets(options, model, data, &enumeration);
    sets = found.size();
    fresh = static_cast<size_t>(std::count_if(found.begin(), found.end(), [](const ComponentSet& s) { return s.is_new; }));
  }
  state.counters["sets"] = static_cast<double>(sets);
  state.counters["new"] = static_cast<double>(fresh);
  state.counters["leaves"] = static_cast<double>(enumeration.leaves);
  state.counters["truncated"] = enumeration.truncated ? 1 : 0;
}
BENCHMARK(BM_Enumerate)->Arg(100000)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
