#include "app/stage_em.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>

#include <imgui.h>

#include "app/app_state.h"
#include "app/script.h"
#include "app/session.h"
#include "app/stage_conjoin.h"
#include "app/ui_util.h"

#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/trace.h"

namespace viewaware::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---- The solve.

struct EmInput : StageInput {
  StructureSearchOptions options;
  std::string key;  // EmInputKey
  std::string model_path;  // a model file: re-search its features (`file`)
  BnModelFile file;
  std::string folder, category;  // else: train on this folder
};

// The folder's training features, sources absolute (ResolveModelSource keeps them).
TrainingSet FolderFeatures(const EmInput& input, std::vector<std::string>* warnings) {
  TrainingFolderOptions folder;  // as `viewaware train`
  folder.category = input.category;
  folder.cancel = input.cancel;
  const std::vector<ImageObject> objects = LoadTrainingObjects(input.folder, folder, warnings);
  const CategorySpec spec = LoadCategorySpec(objects.front().category);
  TrainingSet data = ExtractFeatures(FeatureOptions(), spec, objects);
  for (Observation& o : data.observations) o.source = fs::absolute(o.source).lexically_normal().string();
  return data;
}

class Em : public Stage {
 public:
  std::unique_ptr<StageOutput> Run(const StageInput& stage_input,
                                   const std::vector<SolverObserver*>& observers) const override {
    const EmInput& input = As<EmInput>(stage_input);
    auto out = std::make_unique<EmOutput>();
    auto result = std::make_shared<BnResult>();
    try {
      if (input.model_path.empty()) {
        result->model_path = (fs::path(input.folder) / "workbench.model.json").string();
        result->file.data = FolderFeatures(input, &result->warnings);
      } else {
        result->model_path = input.model_path;
        result->file.data = input.file.data;
      }
    } catch (const TrainingCancelled& e) {  // Cancel while the folder's annotations were fitted
      out->cancelled = true;
      out->fit_cancelled = e.what();
      out->brief_report = std::string(kEmStage) + ": " + out->fit_cancelled;
      return out;
    } catch (const InputError& e) {
      out->error = e.what();
    } catch (const std::exception& e) {
      out->error = FormatInputError(input.folder, "", e.what());
    }
    if (!out->error.empty()) {
      out->brief_report = std::string(kEmStage) + ": " + out->error;
      return out;
    }
    StructureSearchOptions options = input.options;
    TraceListRecorder traces;  // every candidate's run (the runner's observer keeps only the last)
    options.em.observers = observers;
    options.em.observers.push_back(&traces);
    // Cancel stops the candidates being fitted too, not only the replay of a finished step.
    if (const std::atomic<bool>* cancel = input.cancel) options.em.stop_requested = [cancel] { return cancel->load(); };
    options.em.source = input.model_path.empty() ? input.folder : input.model_path;
    result->file.has_search = true;
    result->input_key = input.key;
    const bool ok = SearchStructure(options, result->file.data, &result->file.model, &result->file.search);
    result->traces = traces.TakeTraces();
    out->brief_report = ClockFreeSearchReport(result->file);
    out->cancelled = result->cancelled();
    out->candidates = static_cast<int>(result->file.search.candidates.size());
    if (!ok) return out;
    result->posterior = ComputePosterior(result->file.model, result->file.data);
    out->usable = !out->cancelled;
    out->result = std::move(result);
    return out;
  }
};

}  // namespace

std::string ClockFreeSearchReport(const BnModelFile& file) {
  const StructureSearchSummary& search = file.search;
  std::string report = std::string(kEmStage) + ": structure search " + ToString(search.termination) + ", " +
                       std::to_string(search.candidates.size()) + " candidates";
  if (search.chosen < 0) return report + ": " + search.message;
  const StructureCandidate& c = search.candidates[search.chosen];
  char text[96];
  std::snprintf(text, sizeof(text), ", chosen %d: J = %.6g, m = %d: ", search.chosen, c.bic, c.parameters);
  return report + text + c.structure.ToString(file.data.types);
}

namespace {

// The category folder to train on: the open image's, else the dataset's.
std::string TrainingFolder(const AppState& state) {
  if (!state.annotation_path.empty()) {
    const std::string folder = fs::path(state.annotation_path).parent_path().string();
    return folder.empty() ? "." : folder;
  }
  return state.dataset_dir;
}

std::unique_ptr<StageInput> MakeInput(const AppState& state, std::string* why) {
  const EmData& data = EmState(state);
  auto input = std::make_unique<EmInput>();
  input->options = data.options;
  input->key = EmInputKey(state);
  if (!data.model_path.empty()) {
    if (!data.result) {
      *why = "the model file " + data.model_path + " did not open";
      return nullptr;
    }
    input->model_path = data.model_path;
    input->file = data.result->file;
    return input;
  }
  input->folder = TrainingFolder(state);
  if (input->folder.empty()) {
    *why = "open a model file (viewaware train --out) or an image of a category folder";
    return nullptr;
  }
  input->category = state.category;
  return input;
}

// A cancelled search: a finished network stays (its trace back in the slot); else its best so
// far is shown, marked cancelled, without a gallery.
void ApplyCancelled(AppState* state, const EmOutput& out) {
  EmData& data = EmState(state);
  const std::string after = !out.fit_cancelled.empty()
                                ? "the training was cancelled while fitting the folder (" + out.fit_cancelled + ")"
                                : "the structure search was cancelled after " + std::to_string(out.candidates) +
                                      " candidate" + (out.candidates == 1 ? "" : "s");
  if (data.result && !data.result->cancelled()) {
    data.search_note = after + ": the network shown is the one before; Run searches again";
    SelectCandidate(state, data.candidate);
  } else if (out.result) {
    CancelGallery(state);
    data.gallery.clear();
    data.gallery_cancelled = false;
    data.result = out.result;
    data.search_note = after + ": the best structure so far, not the search's choice; Run searches again";
    SelectCandidate(state, -1);
  } else {
    data.search_note = after + ": nothing was fitted; Run searches again";
  }
  PostMessage(state, "em: " + data.search_note);
}

void Apply(AppState* state, const StageOutput& output) {
  const EmOutput& out = As<EmOutput>(output);
  if (out.cancelled) return ApplyCancelled(state, out);
  if (!out.result) return;
  EmData& data = EmState(state);
  data.search_note.clear();
  data.result = out.result;
  for (const std::string& warning : out.result->warnings) PostMessage(state, "em: " + warning);
  SelectCandidate(state, -1);
  StartGallery(state);
}

// The BN's parameters are no image's cameras or cuboids: nothing for the image and 3D views.
DecodedRecord Decode(const AppState&, const StageSlot&, int) { return DecodedRecord(); }

// The network outlives the document's resets: the selected candidate goes back in the slot.
void Reset(AppState* state) {
  if (EmState(*state).result) SelectCandidate(state, EmState(*state).candidate);
}

void OptionsUi(AppState* state) {
  EmData& data = EmState(state);
  int seed = static_cast<int>(data.options.em.seed), restarts = data.options.em.restarts;
  ImGui::PushItemWidth(-90.0f);
  if (ImGui::InputInt("seed", &seed)) data.options.em.seed = static_cast<std::uint64_t>(std::max(0, seed));
  HelpMarker("EM restart i starts from a k-means++ seeding with seed + i (train's --seed).");
  if (ImGui::SliderInt("restarts", &restarts, 1, 16)) data.options.em.restarts = restarts;
  HelpMarker("EM restarts per candidate structure; the best MAP objective wins (train's --restarts).");
  ImGui::SliderInt("max |R|", &data.options.max_r, 1, 12);
  ImGui::SliderInt("max |S|", &data.options.max_styles, 1, 12);
  ImGui::PopItemWidth();
  std::string why;
  const bool up_to_date = EmUpToDate(*state, &why);
  ImGui::BeginDisabled(!up_to_date || state->slot(kEmStage).runner.running());
  if (ImGui::SmallButton("Re-run search")) RerunSearch(state);
  ImGui::EndDisabled();
  HelpMarker(up_to_date ? "The network is up to date with its inputs, so Run does nothing: this runs the "
                          "structure search again anyway (every candidate's EM)."
                        : "Run searches: the inputs (model file or folder, seed, restarts, max |R|, max |S|) "
                          "differ from the shown network's, or there is none.");
  ImGui::TextDisabled("%s", data.model_path.empty() ? "input: the open image's folder"
                                                    : ("input: " + data.model_path).c_str());
}

// ---- Script actions.

void ValidateBnAction(const ActionChecker& check) {
  const json& action = check.action();
  if (check.Has("candidate") && !action["candidate"].is_number_integer() && action["candidate"] != "chosen") {
    check.Fail("candidate", "expected a candidate index or \"chosen\"");
  }
  if (check.Has("hover_image") && !action["hover_image"].is_number_integer() &&
      !action["hover_image"].is_string() && !action["hover_image"].is_null()) {
    check.Fail("hover_image", "expected a training image (index or stem), or null");
  }
  if (check.Has("highlight") && !action["highlight"].is_number_integer() && !action["highlight"].is_null()) {
    check.Fail("highlight", "expected a candidate index, or null");
  }
  if (check.Has("rerun_search") && !action["rerun_search"].is_boolean()) {
    check.Fail("rerun_search", "expected true or false");
  }
}

// The training observation of a stem or an index, or -1.
int FindObservation(const BnResult& result, const json& image) {
  const auto& observations = result.file.data.observations;
  if (image.is_number_integer()) {
    const int k = image.get<int>();
    return k >= 0 && k < static_cast<int>(observations.size()) ? k : -1;
  }
  for (size_t k = 0; k < observations.size(); ++k) {
    if (fs::path(observations[k].source).stem() == image.get<std::string>()) return static_cast<int>(k);
  }
  return -1;
}

void ApplyBnAction(const json& action, ActionContext* context) {
  AppState* state = context->state;
  EmData& data = EmState(state);
  context->effect->frames = 2;
  if (!data.result) {
    ReportError(state, "bn: no network: open a model file or run em first");
    return;
  }
  if (action.contains("candidate")) {
    const int index = action["candidate"] == "chosen" ? -1 : action["candidate"].get<int>();
    std::string why;
    if (!SelectCandidate(state, index, &why)) ReportError(state, "bn: " + why);
  }
  if (action.contains("hover_image")) {
    const json& image = action["hover_image"];
    data.forced_image = image.is_null() ? -1 : FindObservation(*data.result, image);
    if (!image.is_null() && data.forced_image < 0) {
      ReportError(state, "bn: no training image " + image.dump() + " in the network");
    }
  }
  if (action.contains("highlight")) {
    const int count = static_cast<int>(data.result->traces.size());
    data.forced_candidate = action["highlight"].is_null() ? -1 : action["highlight"].get<int>();
    if (data.forced_candidate >= count) {
      ReportError(state, "bn: no candidate " + std::to_string(data.forced_candidate) + " to highlight: " +
                             std::to_string(count) + " EM runs");
      data.forced_candidate = -1;
    }
  }
  if (action.value("rerun_search", false)) RerunSearch(state);
}

void ValidateGalleryAction(const ActionChecker& check) {
  const json& action = check.action();
  if (check.Has("viewpoint") && !action["viewpoint"].is_number_integer() && action["viewpoint"] != "all") {
    check.Fail("viewpoint", "expected a viewpoint cluster (0..|V|-1) or \"all\"");
  }
  if (check.Has("count") && !(action["count"].is_number_integer() && action["count"] >= 1 && action["count"] <= 64)) {
    check.Fail("count", "expected 1..64 objects");
  }
}

void ApplyGalleryAction(const json& action, ActionContext* context) {
  AppState* state = context->state;
  EmData& data = EmState(state);
  context->effect->frames = 2;
  if (action.contains("viewpoint")) {
    const int v = action["viewpoint"] == "all" ? -1 : action["viewpoint"].get<int>();
    const int viewpoints = data.result ? data.result->file.data.viewpoints : 0;
    if (v >= viewpoints) {
      ReportError(state, "gallery: viewpoint " + std::to_string(v) + " is outside 0.." +
                             std::to_string(viewpoints - 1) + " (the model's viewpoint clusters)");
      return;
    }
    data.viewpoint = v;
  }
  data.gallery_count = action.value("count", data.gallery_count);
  StartGallery(state);
}

void ValidateGalleryOpen(const ActionChecker& check) {
  check.Number("index", true);
  if (!check.action()["index"].is_number_integer()) check.Fail("index", "expected a gallery index");
}

void ApplyGalleryOpen(const json& action, ActionContext* context) {
  std::string why;
  if (!OpenGalleryItem(context->state, action["index"].get<int>(), &why)) {
    ReportError(context->state, "gallery_open: " + why);
  }
  context->effect->frames = 2;
}

// ---- The gallery's work: enumerate, keep the connected, composite.

struct GalleryWork {
  std::shared_ptr<const BnResult> result;
  int viewpoint = -1, count = 8;
  std::shared_ptr<SourceCache> cache;
};

void Composite(const GalleryWork& work, GalleryJob* job) {
  const BnResult& result = *work.result;
  const TrainingSet& data = result.file.data;
  CategorySpec category;
  std::vector<GalleryItem> items;
  try {
    category = LoadCategorySpec(data.category);
    EnumerationOptions options;
    options.viewpoint = work.viewpoint;
    EnumerationSummary summary;
    const std::vector<ComponentSet> sets = EnumerateComponentSets(options, result.file.model, data, &summary);
    if (!summary.message.empty()) throw InputError(result.model_path, "enumeration", summary.message);
    for (const ComponentSet& set : sets) {
      if (static_cast<int>(items.size()) >= work.count) break;
      if (!ComponentSetConnects(category, data, set)) continue;
      GalleryItem item;
      item.set = set;
      item.spec = SynthesisComposeSpec(result.file, result.model_path, category.base_type, set);
      items.push_back(std::move(item));
    }
  } catch (const InputError& e) {
    std::lock_guard<std::mutex> lock(job->mutex);
    job->error = e.what();
    return;
  }
  job->total = static_cast<int>(items.size());
  ComposeOptions options;
  size_t composited = 0;
  for (; composited < items.size() && !job->cancel; ++composited) {
    GalleryItem& item = items[composited];
    try {
      Composition composition;
      Compose(item.spec, options, work.cache.get(), &composition);
      item.composite = std::move(composition.composite);
    } catch (const std::exception& e) {
      item.error = e.what();
    }
    ++job->done;
  }
  // Cancelled: only the objects composited, none shown as "did not compose".
  job->cancelled = composited < items.size();
  items.resize(composited);
  std::lock_guard<std::mutex> lock(job->mutex);
  job->items = std::move(items);
}

bool AcceptsFile(const std::string& path) { return IsBnModelFile(path); }

}  // namespace

GalleryJob::~GalleryJob() {
  cancel = true;
  if (thread.joinable()) thread.join();
}

StageDescriptor EmStage() {
  StageDescriptor d;
  d.name = kEmStage;
  d.input = StageInputKind::kDataset;
  d.make_stage = [] { return std::unique_ptr<Stage>(new Em()); };
  d.make_data = [] { return std::unique_ptr<StageData>(new EmData()); };
  d.make_input = MakeInput;
  d.apply = Apply;
  d.reset = Reset;
  d.decode = Decode;
  d.options_ui = OptionsUi;
  d.tabs = {{"gallery", "Gallery", PanelPlace::kInspectorTab, DrawBnGalleryTab, false},
            {"cpts", "CPTs", PanelPlace::kInspectorTab, DrawBnCptTab, false}};
  d.actions = {{"bn", ValidateBnAction, ApplyBnAction},
               {"gallery", ValidateGalleryAction, ApplyGalleryAction},
               {"gallery_open", ValidateGalleryOpen, ApplyGalleryOpen}};
  d.up_to_date = EmUpToDate;
  d.accepts_file = AcceptsFile;
  d.open_file = OpenBnModel;
  d.image_view = DrawBnCurvesView;
  d.scene_view = DrawBnPosteriorView;
  return d;
}

EmData& EmState(AppState* state) { return state->data<EmData>(kEmStage); }
const EmData& EmState(const AppState& state) { return state.data<EmData>(kEmStage); }

bool IsBnModelFile(const std::string& path) {
  if (fs::path(path).extension() != ".json") return false;
  try {
    const json document = json::parse(ReadFileToString(path));
    return document.is_object() && document.value("format", "") == "viewaware-bn";
  } catch (const std::exception&) {
    return false;
  }
}

bool OpenBnModel(AppState* state, const std::string& path) {
  BnModelFile file;
  try {
    file = ReadBnModelFile(path);
  } catch (const InputError& e) {
    ReportError(state, e.what());
    return false;
  }
  for (Observation& o : file.data.observations) o.source = ResolveModelSource(path, o.source);
  CloseDocument(state);
  EmData& data = EmState(state);
  CancelGallery(state);
  data.gallery.clear();
  data.cache = std::make_shared<SourceCache>();
  data.model_path = path;
  auto result = std::make_shared<BnResult>();
  result->model_path = path;
  result->file = std::move(file);
  result->posterior = ComputePosterior(result->file.model, result->file.data);
  data.result = result;
  data.candidate = -1;
  data.forced_image = -1;
  // The training images' folder is the dataset (the list, the thumbnails, Run's input).
  std::error_code error;
  if (!result->file.data.observations.empty()) {
    const fs::path folder = fs::path(result->file.data.observations.front().source).parent_path();
    if (fs::is_directory(folder, error)) OpenDataset(state, folder.string());
  }
  state->active_stage = kEmStage;
  if (state->dataset.empty()) {
    ReportError(state, FormatInputError(path, "training[0].source", "the training images' folder is missing"));
    return true;  // the file's own search, posterior and CPTs still show
  }
  RunStage(state, kEmStage);
  return true;
}

std::string EmInputKey(const AppState& state) {
  const EmData& data = EmState(state);
  const StructureSearchOptions& o = data.options;
  std::string key = "seed " + std::to_string(o.em.seed) + ", " + std::to_string(o.em.restarts) + " restarts, max |R| " +
                    std::to_string(o.max_r) + ", max |S| " + std::to_string(o.max_styles);
  if (!data.model_path.empty()) return "model " + data.model_path + ", " + key;
  const std::string folder = TrainingFolder(state);
  key = "folder " + folder + ", category '" + state.category + "', " + key;
  // The annotations as they are on disk: an edited or added one trains differently.
  std::error_code error;
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    if (entry.path().extension() != ".json") continue;
    const auto time = fs::last_write_time(entry.path(), error).time_since_epoch().count();
    files.push_back(entry.path().filename().string() + " " + std::to_string(fs::file_size(entry.path(), error)) +
                    " " + std::to_string(time));
  }
  std::sort(files.begin(), files.end());
  for (const std::string& file : files) key += "\n" + file;
  return key;
}

bool EmUpToDate(const AppState& state, std::string* why) {
  const EmData& data = EmState(state);
  if (data.force_search || !data.result || data.result->cancelled() || data.result->traces.empty() ||
      data.result->input_key != EmInputKey(state)) {
    return false;
  }
  *why = "the network is up to date (" + data.result->input_key.substr(0, data.result->input_key.find('\n')) +
         "): nothing to run; \"Re-run search\" in the solver panel searches again";
  return true;
}

void RerunSearch(AppState* state) {
  EmData& data = EmState(state);
  data.force_search = true;
  RunStage(state, kEmStage);
  data.force_search = false;
}

bool SelectCandidate(AppState* state, int index, std::string* why) {
  EmData& data = EmState(state);
  if (!data.result) {
    if (why) *why = "no network";
    return false;
  }
  const BnResult& result = *data.result;
  const int count = static_cast<int>(result.file.search.candidates.size());
  if (index < 0) index = result.file.search.chosen;
  if (index < 0 || index >= count) {
    if (why) *why = "no candidate " + std::to_string(index) + ": the search has " + std::to_string(count);
    return false;
  }
  data.candidate = index;
  StageSlot& slot = state->slot(kEmStage);
  if (index < static_cast<int>(result.traces.size())) {
    slot.trace = result.traces[index];
    slot.seen_version = slot.runner.version();
  } else {
    slot.trace = Trace();
  }
  slot.iteration = std::max(0, static_cast<int>(slot.trace.iterations.size()) - 1);
  slot.follow = false;
  slot.energy_plot.auto_fit = true;
  return true;
}

bool GalleryBusy(const AppState& state) {
  const EmData& data = EmState(state);
  return data.job && data.job->running;
}

void CancelGallery(AppState* state) {
  EmData& data = EmState(state);
  if (!data.job) return;
  data.job->cancel = true;
  if (data.job->thread.joinable()) data.job->thread.join();
  data.job.reset();
}

void StopGallery(AppState* state) {
  if (GalleryBusy(*state)) EmState(state).job->cancel = true;
}

void StartGallery(AppState* state) {
  EmData& data = EmState(state);
  CancelGallery(state);
  data.gallery.clear();
  data.gallery_cancelled = false;
  data.gallery_requested = 0;
  data.gallery_error.clear();
  ++data.gallery_version;
  if (!data.result) return;
  GalleryWork work{data.result, data.viewpoint, data.gallery_count, data.cache};
  data.job = std::make_unique<GalleryJob>();
  GalleryJob* job = data.job.get();
  job->running = true;
  if (state->headless) {
    Composite(work, job);
    job->running = false;
    PollGallery(state);
    return;
  }
  job->thread = std::thread([work, job] {
    Composite(work, job);
    job->running = false;
  });
}

void PollGallery(AppState* state) {
  EmData& data = EmState(state);
  if (!data.job || data.job->running) return;
  if (data.job->thread.joinable()) data.job->thread.join();
  {
    std::lock_guard<std::mutex> lock(data.job->mutex);
    data.gallery = std::move(data.job->items);
    data.gallery_error = data.job->error;
  }
  data.gallery_cancelled = data.job->cancelled;
  data.gallery_requested = data.job->total;
  data.job.reset();
  ++data.gallery_version;
  if (!data.gallery_error.empty()) ReportError(state, data.gallery_error);
  if (data.gallery_cancelled) {
    PostMessage(state, "gallery: cancelled after " + std::to_string(data.gallery.size()) + " of " +
                           std::to_string(data.gallery_requested) + " composites");
  }
}

bool OpenGalleryItem(AppState* state, int index, std::string* why) {
  EmData& data = EmState(state);
  if (index < 0 || index >= static_cast<int>(data.gallery.size())) {
    *why = "no gallery object " + std::to_string(index) + ": the gallery has " +
           std::to_string(data.gallery.size());
    return false;
  }
  const ComposeSpec spec = data.gallery[index].spec;  // OpenComposeSpec resets the stages
  return OpenComposeSpec(state, spec);
}

std::vector<double> MapObjective(const Trace& trace) {
  std::vector<double> values;
  for (const IterationRecord& record : trace.iterations) values.push_back(-record.cost);
  return values;
}

}  // namespace viewaware::app
