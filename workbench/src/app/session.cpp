#include "app/session.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "app/annotate_check.h"
#include "app/commands.h"
#include "app/stage_annotate.h"
#include "app/stage_calibration.h"
#include "viewaware/demo.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace fs = std::filesystem;

namespace {

constexpr const char* kDemoMarker = ".complete";

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

void AddError(AppState* state, const std::string& message) { ReportError(state, message); }

// The stage that opens `path` as a document of its own (a compose spec), or null.
const StageDescriptor* StageAcceptingFile(const std::string& path) {
  for (const StageDescriptor& stage : Stages()) {
    if (stage.accepts_file && stage.open_file && stage.accepts_file(path)) return &stage;
  }
  return nullptr;
}

void ClearStages(AppState* state) {
  for (auto& slot : state->stages) ResetStage(state, slot->name());
  state->hovered_bar = state->forced_hovered_bar = -1;
}

// The stage's apply, then its `next` stage when the solve was usable.
void CollectOutput(AppState* state, StageSlot* slot, std::unique_ptr<StageOutput> output) {
  if (!output->error.empty()) AddError(state, output->error);
  slot->stage->apply(state, *output);
  // After a solve, its next when "fit after calibration"; after annotate (no solve), the
  // calibration of the annotation it built when live re-solve is on.
  const bool wanted = slot->stage->iterative ? state->run_next_stage : state->live_resolve;
  const bool chain = !slot->stage->next.empty() && output->usable && wanted && !slot->rerun_pending;
  slot->output = std::move(output);
  if (chain) RunStage(state, slot->stage->next);
}

}  // namespace

std::string DefaultDemoDir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
    return (fs::path(xdg) / "viewaware" / "demo").string();
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    return (fs::path(home) / ".cache" / "viewaware" / "demo").string();
  }
  return "viewaware-demo";
}

namespace {

// ".complete_v2" for the full demo, ".complete_v2_chair_2" for a subset (v: the generator's
// version, so that an older cache is regenerated).
fs::path DemoMarker(const std::string& dir, const DemoOptions& options) {
  const bool full = options.category == "all" && options.count == 0;
  const std::string versioned =
      std::string(kDemoMarker) + "_v" + std::to_string(kDemoGeneratorVersion);
  return fs::path(dir) / (full ? versioned
                               : versioned + "_" + options.category + "_" +
                                     std::to_string(options.count));
}

}  // namespace

DemoOptions AppDemoOptions(const std::string& category, int count) {
  DemoOptions options;
  options.category = category;
  options.count = count;
  options.seed = 1;
  options.noise_px = 1.0;
  return options;
}

bool DemoDatasetReady(const std::string& dir, const DemoOptions& options) {
  std::error_code error;
  return fs::exists(DemoMarker(dir, AppDemoOptions()), error) ||
         fs::exists(DemoMarker(dir, options), error);
}

void EnsureDemoDataset(AppState* state) { EnsureDemoDataset(state, state->demo_options); }

void EnsureDemoDataset(AppState* state, const DemoOptions& options) {
  if (DemoDatasetReady(state->demo_dir, options)) {
    OpenDataset(state, state->demo_dir);
    return;
  }
  const std::string dir = state->demo_dir;
  const fs::path marker = DemoMarker(dir, options);
  if (state->headless) {
    try {
      GenerateDemoDataset(options, dir);
      WriteFileAtomically(marker.string(), "ok\n");
    } catch (const InputError& e) {
      AddError(state, e.what());
      return;
    }
    OpenDataset(state, dir);
    return;
  }
  if (state->demo_progress) return;  // already generating
  state->demo_progress = std::make_unique<AppState::DemoProgressState>();
  AppState::DemoProgressState* progress = state->demo_progress.get();
  progress->running = true;
  progress->thread = std::thread([progress, options, dir, marker] {
    try {
      GenerateDemoDataset(options, dir, [progress](int done, int total) {
        progress->done = done;
        progress->total = total;
        return !progress->cancel;
      });
      if (!progress->cancel) WriteFileAtomically(marker.string(), "ok\n");
    } catch (const InputError& e) {
      progress->error = e.what();
    }
    progress->finished = true;
    progress->running = false;
  });
}

void CancelDemo(AppState* state) {
  if (state->demo_progress) state->demo_progress->cancel = true;
}

void PollDemo(AppState* state) {
  if (!state->demo_progress || !state->demo_progress->finished) return;
  state->demo_progress->thread.join();
  const std::string error = state->demo_progress->error;
  const bool cancelled = state->demo_progress->cancel;
  const int done = state->demo_progress->done;
  state->demo_progress.reset();
  if (!error.empty()) {
    AddError(state, error);
  } else if (!cancelled || done > 0) {
    // Cancelled: the images written so far. Done: the first image opens when nothing is.
    if (OpenDataset(state, state->demo_dir) && !cancelled && !state->object) {
      SelectEntry(state, 0);
    }
    if (cancelled) {
      PostMessage(state, "demo generation cancelled after " + std::to_string(done) + " images");
    }
  }
}

bool OpenPath(AppState* state, const std::string& path) {
  std::error_code error;
  if (!fs::exists(path, error)) {
    // A failed open leaves what is open as it was (its unsaved edits, its undo history).
    AddError(state, FormatInputError(path, "", "no such file"));
    return false;
  }
  bool opened = false;
  if (fs::is_directory(path, error)) {
    opened = OpenDataset(state, path);
  } else if (EndsWith(path, ".jsonl")) {
    opened = OpenTrace(state, path);
  } else if (const StageDescriptor* stage = StageAcceptingFile(path)) {
    opened = stage->open_file(state, path);
  } else {
    opened = OpenAnnotation(state, path);
  }
  if (opened) AddRecentFile(state, path);
  return opened;
}

void CloseDocument(AppState* state) {
  ClearStages(state);
  state->object.reset();
  state->annotation.reset();
  state->spec.reset();
  state->camera.reset();
  state->warnings.clear();
  state->annotation_path.clear();
  state->trace_path.clear();
  state->status.clear();
  state->selected_component = state->hovered_component = -1;
  ClearHistory(state);
}

bool OpenDataset(AppState* state, const std::string& dir) {
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    AddError(state, FormatInputError(dir, "", "not a folder"));
    return false;
  }
  std::vector<DatasetEntry> entries;
  for (auto it = fs::recursive_directory_iterator(dir, error);
       !error && it != fs::recursive_directory_iterator(); it.increment(error)) {
    const fs::path p = it->path();
    const std::string name = p.filename().string();
    if (!it->is_regular_file() || p.extension() != ".json" || name == "category.json" ||
        EndsWith(name, ".truth.json") || EndsWith(name, ".spec.json")) {
      continue;
    }
    DatasetEntry entry;
    entry.path = p.string();
    entry.stem = p.stem().string();
    try {
      entry.category = ResolveCategory(entry.path, state->category).name;
    } catch (const InputError&) {
      entry.category = "";
    }
    entries.push_back(entry);
  }
  if (error) {
    AddError(state, FormatInputError(dir, "", error.message()));
    return false;
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.category != b.category ? a.category < b.category : a.stem < b.stem;
  });
  if (entries.empty()) {
    AddError(state, FormatInputError(dir, "", "no LabelMe annotations (*.json) in the folder"));
    return false;
  }
  state->dataset = std::move(entries);
  state->dataset_dir = dir;
  state->selected_entry = -1;
  return true;
}

bool OpenAnnotation(AppState* state, const std::string& path) {
  // Everything is read before what is open is closed: a file that cannot be opened leaves the
  // open document, its unsaved edits and its undo history as they were.
  AnnotationCheck check;
  try {
    // The file first: a file that is not LabelMe says so, whatever its folder lacks.
    AnnotationDocument document = OpenAnnotationDocument(path);
    CategorySpec spec = ResolveCategory(path, state->category);
    check = CheckAnnotation(document.labelme, *document.image, &spec,
                            CalibrationState(*state).options);
    CloseDocument(state);
    state->annotation = std::move(document);
    ++state->object_id;
    state->spec = std::move(spec);
    state->warnings = check.warnings;
    state->annotation_path = path;
  } catch (const InputError& e) {
    AddError(state, e.what());
    return false;
  } catch (const std::exception& e) {
    AddError(state, FormatInputError(path, "", e.what()));
    return false;
  }
  state->selected_component = state->hovered_component = -1;
  state->image_view.FitView();
  state->fit_scene_view = true;
  AnnotateState(state).problems = check.problems;
  if (!check.object) {
    // Incomplete (an imported file has no frame) or wrong: it opens to be annotated, each
    // problem shown at its shape.
    ShowAnnotateStage(state);
    return true;
  }
  state->object = std::move(check.object);
  if (state->autosave && FindNewerAutosave(path, state->annotation->labelme.shapes, nullptr)) {
    ShowAnnotateStage(state);  // offers the autosave first
    return true;
  }
  const std::string& first = FirstStageTaking(StageInputKind::kImageObject).name;
  state->active_stage = first;
  RunStage(state, first);
  return true;
}

bool MatchesFilter(const DatasetEntry& entry, const std::string& filter) {
  if (filter.empty()) return true;
  const auto lower = [](std::string text) {
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return text;
  };
  const std::string needle = lower(filter);
  return lower(entry.stem).find(needle) != std::string::npos ||
         lower(entry.category).find(needle) != std::string::npos;
}

std::vector<int> FilteredEntries(const AppState& state) {
  std::vector<int> rows;
  for (size_t i = 0; i < state.dataset.size(); ++i) {
    if (MatchesFilter(state.dataset[i], state.dataset_filter)) rows.push_back(static_cast<int>(i));
  }
  return rows;
}

bool SelectEntry(AppState* state, int index) {
  if (index < 0 || index >= static_cast<int>(state->dataset.size())) return false;
  if (!OpenAnnotation(state, state->dataset[index].path)) return false;  // the list keeps its row
  state->selected_entry = index;
  return true;
}

int FindEntry(const AppState& state, const std::string& stem_or_path) {
  for (size_t i = 0; i < state.dataset.size(); ++i) {
    if (state.dataset[i].stem == stem_or_path || state.dataset[i].path == stem_or_path) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

namespace {

// The source annotation of the traces, when found where a header says or beside the file.
std::string FindTraceSource(const std::vector<Trace>& traces, const std::string& path) {
  for (const Trace& trace : traces) {
    if (trace.header.source.empty()) continue;
    const fs::path s(trace.header.source);
    std::error_code error;
    for (const fs::path& candidate :
         {s, fs::path(path).parent_path() / s, fs::path(path).parent_path() / s.filename()}) {
      if (fs::is_regular_file(candidate, error)) return candidate.string();
    }
  }
  return "";
}

// Opens the source and runs the first stage alone (its camera projects the replayed
// cuboids); without a source, closes the open annotation. Returns whether a source opened.
bool OpenTraceSource(AppState* state, const std::string& source) {
  const bool run_next = state->run_next_stage;
  state->run_next_stage = false;
  bool opened = false;
  if (!source.empty()) {
    opened = OpenAnnotation(state, source);
    FinishStages(state);
  } else {
    ClearStages(state);
    state->object.reset();
    state->annotation.reset();
    state->spec.reset();
    state->annotation_path.clear();
  }
  state->run_next_stage = run_next;
  if (!opened) state->selected_entry = -1;
  return opened;
}

// Each trace of a registered stage into its slot, the cursor at its last iteration; the last
// one becomes the active stage. Returns false when no trace belongs to a registered stage.
bool ReplayTraces(AppState* state, std::vector<Trace> traces) {
  bool any = false;
  for (Trace& trace : traces) {
    const StageDescriptor* stage = FindStage(trace.header.stage);
    if (stage == nullptr) continue;
    StageSlot& slot = state->slot(stage->name);
    slot.trace = std::move(trace);
    slot.from_file = true;
    slot.follow = false;
    slot.iteration = std::max(0, static_cast<int>(slot.trace.iterations.size()) - 1);
    slot.energy_plot = viz::LinePlotState();
    slot.output.reset();
    state->active_stage = stage->name;
    any = true;
  }
  return any;
}

}  // namespace

bool OpenTrace(AppState* state, const std::string& path) {
  std::vector<Trace> traces;
  try {
    traces = ReadTraces(path);
  } catch (const InputError& e) {
    AddError(state, e.what());
    return false;
  }
  if (traces.empty()) {
    AddError(state, FormatInputError(path, "", "the file holds no trace"));
    return false;
  }
  const std::string source = FindTraceSource(traces, path);
  const bool opened_source = OpenTraceSource(state, source);
  if (!ReplayTraces(state, std::move(traces))) {
    AddError(state, FormatInputError(path, "stage",
                                     "no " + StageNames(" or ") + " trace in the file"));
    return false;
  }
  state->trace_path = path;
  for (const auto& slot : state->stages) {
    if (!state->camera) state->camera = DecodeCursor(*state, *slot).camera;
  }
  state->status = "replaying " + path + (opened_source ? " with " + source : " (no source image)");
  return true;
}

void RunStage(AppState* state, const std::string& name) {
  StageSlot& slot = state->slot(name);
  std::string why;
  if (slot.stage->up_to_date && !slot.runner.running() && slot.stage->up_to_date(*state, &why)) {
    PostMessage(state, name + ": " + why);
    return;
  }
  std::unique_ptr<StageInput> input = slot.stage->make_input(*state, &why);
  if (!input) {
    AddError(state, name + ": " + why);
    return;
  }
  if (slot.from_file) {
    // A weight touched while replaying: the file's run stays, beside the new one.
    slot.recorded = std::move(slot.trace);
    PostMessage(state, name + ": re-solving; the recorded run from the file stays in the "
                              "energy plot as \"recorded\"");
  }
  slot.rerun_pending = false;
  slot.from_file = false;
  slot.follow = true;
  slot.playing = false;
  slot.iteration = 0;
  ++slot.solves_started;
  slot.output.reset();
  slot.energy_plot.auto_fit = true;
  slot.runner.Start(slot.stage->make_stage(), std::move(input), state->headless);
  if (state->headless) PollStages(state, 0.0);
}

void RequestResolve(AppState* state, const std::string& name) {
  StageSlot& slot = state->slot(name);
  if (slot.runner.running()) {
    slot.runner.Cancel();
    slot.rerun_pending = true;
    return;
  }
  RunStage(state, name);
}

void ResetStage(AppState* state, const std::string& name) {
  StageSlot& slot = state->slot(name);
  slot.runner.Cancel();
  slot.runner.Join();
  slot.runner.TakeOutput();
  slot.seen_version = slot.runner.version();
  slot.trace = Trace();
  slot.iteration = 0;
  slot.follow = true;
  slot.playing = false;
  slot.output.reset();
  slot.energy_plot = viz::LinePlotState();
  slot.rerun_pending = false;
  slot.from_file = false;
  slot.recorded.reset();
  if (slot.stage->reset) slot.stage->reset(state);
}

void StepStage(AppState* state, const std::string& name) {
  StageSlot& slot = state->slot(name);
  if (slot.trace.iterations.empty() && !slot.runner.running()) {
    RunStage(state, name);
    SetIteration(state, name, 0);
    return;
  }
  SetIteration(state, name, slot.iteration + 1);
}

void SetIteration(AppState* state, const std::string& name, int iteration) {
  StageSlot& slot = state->slot(name);
  const int last = std::max(0, static_cast<int>(slot.trace.iterations.size()) - 1);
  slot.iteration = std::clamp(iteration, 0, last);
  slot.follow = false;
}

namespace {

// The live trace: the cursor follows it, or stays inside it.
void CopyLiveTrace(StageSlot* slot) {
  slot->seen_version = slot->runner.version();
  slot->trace = slot->runner.Snapshot();
  const int last = std::max(0, static_cast<int>(slot->trace.iterations.size()) - 1);
  slot->iteration = slot->follow ? last : std::min(slot->iteration, last);
}

void AdvancePlay(StageSlot* slot, double dt_s) {
  const int last = static_cast<int>(slot->trace.iterations.size()) - 1;
  slot->play_accumulator += dt_s;
  const double period = 1.0 / std::max(0.1f, slot->play_rate);
  while (slot->play_accumulator >= period) {
    slot->play_accumulator -= period;
    if (slot->iteration < last) ++slot->iteration;
  }
  if (slot->iteration >= last && !slot->runner.running()) slot->playing = false;
}

// The active stage's state: solving, its brief report, or a replayed trace's summary.
void UpdateStatus(AppState* state) {
  const StageSlot& active = state->active();
  if (active.runner.running()) {
    state->status = active.name() + ": solving, iteration " +
                    std::to_string(active.trace.iterations.size());
  } else if (active.output) {
    state->status = active.output->brief_report;
    if (!active.trace.iterations.empty() &&
        std::abs(active.trace.iterations.back().cost) < kRoundOffCost) {
      state->status = "converged to round-off (cost ~0): " + state->status;
    }
  } else if (!active.trace.iterations.empty()) {
    const SolveSummary& s = active.trace.summary;
    state->status = active.trace.header.stage + ": " + ToString(s.termination) + " after " +
                    std::to_string(s.iterations) + " iterations" +
                    (s.message.empty() ? "" : ": " + s.message);
  }
}

}  // namespace

void PollStages(AppState* state, double dt_s) {
  for (auto& owned : state->stages) {
    StageSlot& slot = *owned;
    if (slot.runner.version() != slot.seen_version) CopyLiveTrace(&slot);
    if (std::unique_ptr<StageOutput> output = slot.runner.TakeOutput()) {
      CopyLiveTrace(&slot);
      const bool rerun = slot.rerun_pending;
      CollectOutput(state, &slot, std::move(output));
      if (rerun) RunStage(state, slot.name());
    }
    if (slot.playing) AdvancePlay(&slot, dt_s);
  }
  UpdateStatus(state);
}

void FinishStages(AppState* state) {
  for (int round = 0; round < 4; ++round) {
    for (auto& slot : state->stages) slot->runner.Join();
    PollStages(state, 0.0);
  }
}

const IterationRecord* CurrentRecord(const StageSlot& slot) {
  if (slot.trace.iterations.empty()) return nullptr;
  return &slot.trace.iterations[std::clamp(slot.iteration, 0,
                                           static_cast<int>(slot.trace.iterations.size()) - 1)];
}

namespace {

// The active stage's slot, then every slot in registry order (the active one again).
std::vector<const StageSlot*> ActiveFirst(const AppState& state) {
  std::vector<const StageSlot*> order = {&state.active()};
  for (const auto& slot : state.stages) order.push_back(slot.get());
  return order;
}

}  // namespace

DecodedRecord DecodeCursor(const AppState& state, const StageSlot& slot) {
  return slot.stage->decode ? slot.stage->decode(state, slot, slot.iteration) : DecodedRecord();
}

std::optional<Camera> DisplayCamera(const AppState& state) {
  const DecodedRecord record = DecodeCursor(state, state.active());
  return record.camera ? record.camera : state.camera;
}

const StageSlot* CuboidSource(const AppState& state, std::vector<Cuboid>* cuboids) {
  for (const StageSlot* slot : ActiveFirst(state)) {
    DecodedRecord record = DecodeCursor(state, *slot);
    if (record.cuboids.empty()) continue;
    if (cuboids != nullptr) *cuboids = std::move(record.cuboids);
    return slot;
  }
  return nullptr;
}

std::vector<Cuboid> DisplayCuboids(const AppState& state) {
  std::vector<Cuboid> cuboids;
  CuboidSource(state, &cuboids);
  return cuboids;
}

std::vector<std::string> ComponentNames(const AppState& state) {
  std::vector<std::string> names;
  if (state.object) {
    for (const Component& component : state.object->components) names.push_back(component.name());
    return names;
  }
  for (const StageSlot* slot : ActiveFirst(state)) {
    names = DecodeCursor(state, *slot).components;
    if (!names.empty()) break;
  }
  return names;
}

void ReportError(AppState* state, const std::string& message) {
  state->errors.push_back(message);
  state->messages.push_back({"error: " + message, state->clock_s});
}

void PostMessage(AppState* state, const std::string& text) {
  state->messages.push_back({text, state->clock_s});
}

const AppState::Message* RecentMessage(const AppState& state) {
  if (state.messages.empty()) return nullptr;
  const AppState::Message& last = state.messages.back();
  return state.clock_s - last.time_s < kMessageSeconds ? &last : nullptr;
}

double NextTimedChange(const AppState& state) {
  constexpr double kIdleWake = 10.0;  // seconds; nothing changes on its own, wake rarely anyway
  const AppState::Message* recent = RecentMessage(state);
  if (recent == nullptr) return kIdleWake;
  return std::clamp(recent->time_s + kMessageSeconds - state.clock_s + 0.05, 0.01, kIdleWake);
}

int FindComponentByName(const AppState& state, const std::string& name) {
  const std::vector<std::string> names = ComponentNames(state);
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace viewaware::app
