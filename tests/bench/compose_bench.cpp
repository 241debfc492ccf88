// The compose stage per 640x480 composite (issue 10's targets: stitching <= 20 ms; recording
// the conjoin trace <= 1.05x the solve without observers).
//   BM_Stitch           3D conjoin + warps + BFS 2D conjoin + layering, on prepared sources
//   BM_Conjoin/Traced   the conjoin solve alone, without and with a TraceRecorder
//   BM_ConjoinTraceRatio  the two interleaved, the ratio as a counter (what the target is
//                       about; 1.087 before the header was handed over, 1.046 after; in
//                       instructions, --callgrind below, 1.099 and 1.053)
//   BM_Warp, BM_Conjoin2d, BM_Layer   the steps after it
//   BM_Color            colour optimisation (issue 10: <= 10 ms): shifted palette, choice,
//                       transfer; the dataset's themes and palette (preprocessing) outside
//   BM_ColorDataset     that preprocessing: a theme per image of the folder, the palette
//   BM_ComposeFitted/Cache  what `viewaware compose` does on fitted sources (issue 10: the
//                       whole process <= 150 ms): Compose() with colour, a fresh SourceCache
//                       each time, the sources and themes from a warm on-disk fit cache
//                       (ComposeOptions::cache_dir); /NoCache: the same calibrating and
//                       fitting every source and loading every image of the folder
// The sources (a generated chair case: calibration + cuboid fit) are prepared once, outside
// the timings, as the SourceCache does within a run.
// Run: build/tests/bench/compose_bench
//      build/tests/bench/compose_bench --benchmark_filter=TraceRatio   the trace's cost, timed
//      valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=/tmp/cg.MODE
//          build/tests/bench/compose_bench --callgrind=MODE[:SOLVES]   (MODE plain | traced)
//          the same in instructions (deterministic; compare callgrind_annotate's totals)
#include <benchmark/benchmark.h>
#include <valgrind/callgrind.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "viewaware/compose.h"
#include "viewaware/demo.h"
#include "viewaware/geometry.h"
#include "viewaware/trace.h"

namespace {

using namespace viewaware;

const std::string& Dir() {
  static const std::string dir = [] {
    const std::string out =
        (std::filesystem::temp_directory_path() / "viewaware_compose_bench").string();
    DemoOptions options;
    options.category = "chair";
    options.count = 4;
    options.compose_cases = true;
    GenerateDemoDataset(options, out);
    return out;
  }();
  return dir;
}

SourceCache& Cache() {
  static SourceCache cache;
  return cache;
}

const Composition& Prepared() {
  static const Composition prepared = PrepareComposition(
      ReadComposeSpec(Dir() + "/chair/composites/case_01.spec.json"), ComposeOptions(), &Cache());
  return prepared;
}

void BM_Stitch(benchmark::State& state) {
  const ComposeOptions options;
  Prepared();  // outside the timing
  for (auto _ : state) {
    Composition c = Prepared();
    ConjoinProxies(options, &c);
    WarpComponents(options, &c);
    Conjoin2d(options, &c);
    Layer(options, &c);
    benchmark::DoNotOptimize(c.composite.pixels.data());
  }
}
BENCHMARK(BM_Stitch)->Unit(benchmark::kMillisecond);

void Conjoin(benchmark::State& state, bool traced) {
  for (auto _ : state) {
    state.PauseTiming();
    Composition c = Prepared();
    TraceRecorder recorder;
    ComposeOptions options;
    if (traced) options.observers.push_back(&recorder);
    state.ResumeTiming();
    ConjoinProxies(options, &c);
    benchmark::DoNotOptimize(c.after.contact);
  }
}
void BM_Conjoin(benchmark::State& state) { Conjoin(state, false); }
void BM_ConjoinTraced(benchmark::State& state) { Conjoin(state, true); }
BENCHMARK(BM_Conjoin)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ConjoinTraced)->Unit(benchmark::kMicrosecond);

// What recording the trace costs a user: per benchmark iteration the same conjoin solve once
// without observers and once with a TraceRecorder (the order alternating), each ConjoinProxies
// call timed alone (the copy of the prepared composition and the recorder's construction
// outside, its destruction inside the traced time: a user pays for freeing the trace too).
// Interleaved, so that the load of a shared machine weighs on both alike; the counters are
// medians over the iterations (us) and `ratio` = median traced / median untraced.
void BM_ConjoinTraceRatio(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> plain, traced;
  Composition c;
  bool traced_first = false;
  for (auto _ : state) {
    traced_first = !traced_first;
    for (const bool trace : {traced_first, !traced_first}) {
      state.PauseTiming();
      c = Prepared();
      state.ResumeTiming();
      Clock::time_point start;
      {
        TraceRecorder recorder;
        ComposeOptions options;
        if (trace) options.observers.push_back(&recorder);
        start = Clock::now();
        ConjoinProxies(options, &c);
        benchmark::DoNotOptimize(recorder.trace().iterations.data());
      }
      const double us = std::chrono::duration<double, std::micro>(Clock::now() - start).count();
      (trace ? traced : plain).push_back(us);
    }
  }
  const double p = Median(plain), t = Median(traced);
  state.counters["untraced_us"] = p;
  state.counters["traced_us"] = t;
  state.counters["ratio"] = t / p;
}
BENCHMARK(BM_ConjoinTraceRatio)->Unit(benchmark::kMicrosecond);

// One step after the conjoin, the earlier ones done outside the timing.
template <int kStep>
void Step(benchmark::State& state) {
  const ComposeOptions options;
  Composition conjoined = Prepared();
  ConjoinProxies(options, &conjoined);
  Composition warped = conjoined;
  WarpComponents(options, &warped);
  Composition bfs = warped;
  Conjoin2d(options, &bfs);
  for (auto _ : state) {
    state.PauseTiming();
    Composition c = kStep == 0 ? conjoined : kStep == 1 ? warped : bfs;
    state.ResumeTiming();
    if (kStep == 0) WarpComponents(options, &c);
    if (kStep == 1) Conjoin2d(options, &c);
    if (kStep == 2) Layer(options, &c);
    benchmark::DoNotOptimize(c.components.data());
  }
}
BENCHMARK_TEMPLATE(Step, 0)->Name("BM_Warp")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(Step, 1)->Name("BM_Conjoin2d")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(Step, 2)->Name("BM_Layer")->Unit(benchmark::kMillisecond);

void BM_Color(benchmark::State& state) {
  const ComposeOptions options;
  Composition bfs = Prepared();
  ConjoinProxies(options, &bfs);
  WarpComponents(options, &bfs);
  Conjoin2d(options, &bfs);
  const auto dataset = Cache().Colors(Dir() + "/chair", bfs.category, options);
  const auto model = MakeHueTemplateModel(options.color_options);
  for (auto _ : state) {
    state.PauseTiming();
    Composition c = bfs;
    state.ResumeTiming();
    OptimizeColors(options.color_options, dataset, *model, &c);
    benchmark::DoNotOptimize(c.color.objective);
  }
}
BENCHMARK(BM_Color)->Unit(benchmark::kMillisecond);

void BM_ColorDataset(benchmark::State& state) {
  const ComposeOptions options;
  const CategorySpec& category = Prepared().category;
  for (auto _ : state) {
    SourceCache cache;  // empty: every annotation of the folder loaded
    benchmark::DoNotOptimize(cache.Colors(Dir() + "/chair", category, options)->palette.lab.size());
  }
}
BENCHMARK(BM_ColorDataset)->Unit(benchmark::kMillisecond);

void ComposeFitted(benchmark::State& state, bool disk_cache) {
  const ComposeSpec spec = ReadComposeSpec(Dir() + "/chair/composites/case_01.spec.json");
  ComposeOptions options;
  if (disk_cache) {
    options.cache_dir =
        (std::filesystem::temp_directory_path() / "viewaware_compose_bench_cache").string();
    SourceCache warm;
    Composition c;
    Compose(spec, options, &warm, &c);  // fills the cache, outside the timing
  }
  for (auto _ : state) {
    SourceCache cache;
    Composition c;
    Compose(spec, options, &cache, &c);
    benchmark::DoNotOptimize(c.composite.pixels.data());
  }
}
void BM_ComposeFittedCache(benchmark::State& state) { ComposeFitted(state, true); }
void BM_ComposeFittedNoCache(benchmark::State& state) { ComposeFitted(state, false); }
BENCHMARK(BM_ComposeFittedCache)->Name("BM_ComposeFitted/Cache")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ComposeFittedNoCache)->Name("BM_ComposeFitted/NoCache")->Unit(benchmark::kMillisecond);

// --callgrind=MODE[:SOLVES], MODE plain | traced: instruments exactly SOLVES conjoin solves
// (default 100) of the benchmark's case, after one uninstrumented warm-up solve.
int RunCallgrind(const std::string& spec) {
  const size_t colon = spec.find(':');
  const std::string mode = spec.substr(0, colon);
  const int solves = colon == std::string::npos ? 100 : std::atoi(spec.c_str() + colon + 1);
  if ((mode != "plain" && mode != "traced") || solves < 1) {
    std::fprintf(stderr, "--callgrind=MODE[:SOLVES], MODE plain or traced\n");
    return 2;
  }
  const bool trace = mode == "traced";
  auto solve = [&](Composition* c) {
    TraceRecorder recorder;
    ComposeOptions options;
    if (trace) options.observers.push_back(&recorder);
    ConjoinProxies(options, c);
    return recorder.trace().iterations.size();
  };
  std::vector<Composition> copies(solves + 1, Prepared());
  solve(&copies[solves]);  // warm-up: first-use costs stay out of the count
  size_t records = 0;
  CALLGRIND_ZERO_STATS;
  CALLGRIND_START_INSTRUMENTATION;
  for (int i = 0; i < solves; ++i) records += solve(&copies[i]);
  CALLGRIND_STOP_INSTRUMENTATION;
  CALLGRIND_DUMP_STATS_AT(("compose_bench --callgrind=" + spec).c_str());
  std::printf("callgrind conjoin %s: %d solves, %zu records\n", mode.c_str(), solves, records);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--callgrind=", 12) == 0) return RunCallgrind(argv[i] + 12);
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
