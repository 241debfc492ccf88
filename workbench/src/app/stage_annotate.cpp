#include "app/stage_annotate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/app_state.h"
#include "app/commands.h"
#include "app/session.h"
#include "app/stage_calibration.h"
#include "app/stage_proxy_fit.h"
#include "app/undo.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"
#include "viewaware/json_writers.h"

namespace viewaware::app {
namespace fs = std::filesystem;

// The annotate stage's views, panel and script actions (annotate_view.cpp, annotate_panel.cpp,
// annotate_script.cpp).
void DrawAnnotateImageView(AppState* state, GpuResources* gpu);
void DrawAnnotateOptions(AppState* state);
void DrawAnnotationTab(AppState* state, GpuResources* gpu);
std::vector<ScriptAction> AnnotateScriptActions();

namespace {

using Severity = AnnotationProblem::Severity;

// ---- The solve: the object from the document, and its problems.

struct AnnotateInput : StageInput {
  LabelMeDocument document;
  std::shared_ptr<const Image> image;
  std::optional<CategorySpec> spec;
  CalibrationOptions calibration;  // the frame is checked as calibration will check it
};

std::string Count(size_t n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

class Annotate : public Stage {
 public:
  std::unique_ptr<StageOutput> Run(const StageInput& stage_input,
                                   const std::vector<SolverObserver*>&) const override {
    const AnnotateInput& input = As<AnnotateInput>(stage_input);
    auto out = std::make_unique<AnnotateOutput>();
    out->check = CheckAnnotation(input.document, *input.image, input.spec ? &*input.spec : nullptr,
                                 input.calibration);
    out->shapes = input.document.shapes;
    out->usable = out->check.object.has_value();
    size_t errors = 0, polygons = 0;
    for (const AnnotationProblem& p : out->check.problems) errors += p.severity == Severity::kError;
    for (const LabelMeShape& s : input.document.shapes) polygons += IsPolygonShape(s);
    out->brief_report = std::string(kAnnotateStage) + ": " + Count(polygons, "polygon") + ", " +
                        (out->usable ? "usable" : Count(errors, "error")) + "; " +
                        Count(out->check.problems.size() - errors, "note");
    return out;
  }
};

std::unique_ptr<StageInput> MakeInput(const AppState& state, std::string* why) {
  if (!state.annotation) {
    *why = "no annotation or photo is open";
    return nullptr;
  }
  auto input = std::make_unique<AnnotateInput>();
  input->document = state.annotation->labelme;
  input->image = state.annotation->image;
  input->spec = state.spec;
  input->calibration = CalibrationState(state).options;
  return input;
}

// The stages that take the image object: their results belong to the object now replaced.
void ResetObjectStages(AppState* state) {
  for (const StageDescriptor& stage : Stages()) {
    if (stage.input == StageInputKind::kImageObject) ResetStage(state, stage.name);
  }
}

void Apply(AppState* state, const StageOutput& output) {
  const AnnotateOutput& annotate = As<AnnotateOutput>(output);
  // An output for shapes the document no longer has (an edit, an undo or a handle drag while
  // it ran, which asked for the run that follows) is dropped: its object would undo them.
  if (!state->annotation || !SameShapes(annotate.shapes, state->annotation->labelme.shapes)) return;
  AnnotateState(state).problems = annotate.check.problems;
  if (!annotate.check.object) {
    state->object.reset();
    ResetObjectStages(state);
    return;
  }
  // The solves of the object replaced stay on screen until the next ones replace them, if
  // they are of the same components and a calibration follows; else they would be paired
  // with components they are not of (the view and Save pair them by index).
  std::vector<std::string> before, after;
  if (state->object) {
    for (const Component& c : state->object->components) before.push_back(c.name());
  }
  for (const Component& c : annotate.check.object->components) after.push_back(c.name());
  if (before != after || !state->live_resolve) ResetObjectStages(state);
  state->object = *annotate.check.object;
  state->warnings = annotate.check.warnings;
  const int n = static_cast<int>(state->object->components.size());
  if (state->selected_component >= n) state->selected_component = -1;
  if (state->hovered_component >= n) state->hovered_component = -1;
}

// Everything of the document closed, the user's settings kept (the tool, snapping, the
// magnifier, GrabCut's vertex budget).
void Reset(AppState* state) {
  AnnotateData& data = AnnotateState(state);
  AnnotateData fresh;
  fresh.editor.tool = data.editor.tool;
  fresh.editor.snap = data.editor.snap;
  fresh.magnifier = data.magnifier;
  fresh.grabcut_vertices = data.grabcut_vertices;
  data.editor = std::move(fresh.editor);
  data.problems.clear();
  data.groups.clear();
  data.grabcut.reset();
  data.offered_autosave.reset();
}

// The category of an annotation at `path`: --category, else category.json beside it.
std::optional<CategorySpec> CategoryFor(const AppState& state, const std::string& path) {
  try {
    return ResolveCategory(path, state.category);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

// The camera and the cuboids of the last solves, as `viewaware fit --out` writes them.
void AddSolveResults(const AppState& state, LabelMeDocument* document) {
  document->extra.erase("viewaware_camera");
  document->extra.erase("viewaware_focal_source");
  document->extra.erase("viewaware_cuboids");
  const CalibrationOutput* calibration = CalibrationResult(state);
  if (calibration != nullptr && calibration->usable) {
    document->extra["viewaware_camera"] = CameraToJson(calibration->summary.camera);
    document->extra["viewaware_focal_source"] = ToString(calibration->summary.focal_source);
  }
  const ProxyFitOutput* fit = ProxyFitResult(state);
  if (fit == nullptr || !state.object) return;
  const std::vector<Cuboid>& boxes = fit->usable ? fit->proxies : fit->initial;
  nlohmann::json cuboids = nlohmann::json::array();
  const auto v = [](const Eigen::Vector3d& x) { return nlohmann::json{x.x(), x.y(), x.z()}; };
  for (size_t i = 0; i < boxes.size() && i < state.object->components.size(); ++i) {
    nlohmann::json entry = {{"component", state.object->components[i].name()},
                            {"center", v(boxes[i].center)},
                            {"size", v(boxes[i].size)}};
    if (i < fit->init.size()) {
      entry["init_method"] = ToString(fit->init[i].init_method);
      entry["gauge"] = fit->init[i].gauge;
      entry["shape"] = ToString(fit->init[i].shape);
      entry["taper"] = fit->init[i].taper;
      entry["initial_center"] = v(fit->init[i].cuboid.center);
      entry["initial_size"] = v(fit->init[i].cuboid.size);
    }
    cuboids.push_back(entry);
  }
  document->extra["viewaware_cuboids"] = cuboids;
}

// category.json beside a saved annotation when its folder has none: the built-in's name, or
// the whole spec.
void WriteCategoryBeside(const AppState& state, const std::string& path) {
  const fs::path beside = fs::path(path).parent_path() / "category.json";
  std::error_code error;
  if (!state.spec || fs::exists(beside, error)) return;
  bool builtin = false;
  for (const std::string& name : BuiltinCategoryNames()) builtin = builtin || name == state.spec->name;
  WriteFileAtomically(beside.string(), builtin ? nlohmann::json{{"category", state.spec->name}}.dump() + "\n"
                                               : CategorySpecToJson(*state.spec));
}

}  // namespace

// Whether every instance a type may have is drawn (a type without a bound never is).
namespace {

bool TypeComplete(const LabelMeDocument& document, const ComponentType& type) {
  return type.max_instances > 0 && NextFreeInstance(document, type.name) > type.max_instances;
}

}  // namespace

// The editor's label when unset, foreign, or of a type whose instances are all drawn (a seat
// after the seat): the first type of the category that still has one to draw.
void DefaultLabel(AppState* state) {
  AnnotateEditor& editor = AnnotateState(state).editor;
  if (!state->spec || !state->annotation) return;
  const LabelMeDocument& document = state->annotation->labelme;
  if (editor.label == kOccluderLabel) return;
  if (const ComponentType* type = state->spec->FindType(editor.label); type && !TypeComplete(document, *type)) {
    return;
  }
  editor.label = state->spec->types.front().name;
  for (const ComponentType& type : state->spec->types) {
    if (!TypeComplete(document, type)) {
      editor.label = type.name;
      break;
    }
  }
  editor.instance = NextFreeInstance(document, editor.label);
}

StageDescriptor AnnotateStage() {
  StageDescriptor d;
  d.name = kAnnotateStage;
  d.input = StageInputKind::kAnnotation;
  d.make_stage = [] { return std::unique_ptr<Stage>(new Annotate()); };
  d.make_data = [] { return std::unique_ptr<StageData>(new AnnotateData()); };
  d.make_input = MakeInput;
  d.apply = Apply;
  d.reset = Reset;
  d.options_ui = DrawAnnotateOptions;
  d.tabs = {{"annotation", "Annotation", PanelPlace::kInspectorTab, DrawAnnotationTab, false}};
  d.actions = AnnotateScriptActions();
  d.accepts_file = IsImagePath;
  d.open_file = OpenImage;
  d.image_view = DrawAnnotateImageView;
  d.next = kCalibrationStage;
  d.iterative = false;
  return d;
}

AnnotateData& AnnotateState(AppState* state) { return state->data<AnnotateData>(kAnnotateStage); }
const AnnotateData& AnnotateState(const AppState& state) {
  return state.data<AnnotateData>(kAnnotateStage);
}

bool OpenImage(AppState* state, const std::string& image_path) {
  if (const std::string beside = AnnotationOfImage(image_path); !beside.empty()) {
    return OpenAnnotation(state, beside);
  }
  AnnotationDocument document;
  try {
    document = NewAnnotationDocument(image_path);
  } catch (const InputError& e) {
    ReportError(state, e.what());
    return false;
  }
  CloseDocument(state);
  state->spec = CategoryFor(*state, document.labelme.path);
  state->annotation = std::move(document);
  ++state->object_id;
  state->image_view.FitView();
  state->fit_scene_view = true;
  ShowAnnotateStage(state);
  RunStage(state, kAnnotateStage);
  return true;
}

void ShowAnnotateStage(AppState* state) {
  AnnotateData& data = AnnotateState(state);
  SetTool(&data.editor, data.editor.tool);
  data.editor.selected_shape = data.editor.selected_vertex = -1;
  DefaultLabel(state);
  std::string why;
  if (state->annotation && state->autosave) {
    data.offered_autosave = FindNewerAutosave(state->annotation->labelme.path,
                                              state->annotation->labelme.shapes, &why);
  }
  if (!why.empty()) PostMessage(state, "autosave unreadable, ignored: " + why);
  state->active_stage = kAnnotateStage;
  state->set_shown("annotation", true);
  state->inspector_tab = "annotation";
  state->select_inspector_tab = true;
}

void RestoreAutosave(AppState* state, bool restore) {
  AnnotateData& data = AnnotateState(state);
  if (!data.offered_autosave || !state->annotation) return;
  if (!restore) {
    RemoveAutosave(state->annotation->labelme.path);
    data.offered_autosave.reset();
    PostMessage(state, "autosave discarded");
    RunStage(state, kAnnotateStage);  // and calibration after it, as an open does
    return;
  }
  EditSnapshot before = TakeSnapshot(*state);
  PushUndo(state, before);
  state->annotation->labelme.shapes = data.offered_autosave->shapes;
  data.offered_autosave.reset();
  PostMessage(state, "autosave restored: " + std::to_string(state->annotation->labelme.shapes.size()) +
                         " shapes (Ctrl+Z takes it back)");
  AnnotationChanged(state);
}

void HandleEdit(AppState* state, const EditResult& result) {
  if (!result.message.empty() && (result.committed || !result.changed)) PostMessage(state, result.message);
  if (!result.committed) return;
  EditSnapshot before = TakeSnapshot(*state);
  before.shapes = result.before;
  PushUndo(state, before);
  // The last GrabCut's polygon may have moved in the list or gone: its strokes start over
  // (RunGrabCut and AddGrabCutStroke keep their own session after this).
  AnnotateState(state).grabcut.reset();
  DefaultLabel(state);
  ReassignOfferedAxes(state);  // the frame may have changed
  AnnotationChanged(state);
}

namespace {

// The autosave follows the document: written while it has unsaved edits, removed once it has
// none (an undo back to the saved shapes).
void SyncAutosave(AppState* state) {
  if (!state->autosave) return;
  const AnnotationDocument& annotation = *state->annotation;
  if (!annotation.modified()) {
    RemoveAutosave(annotation.labelme.path);
    return;
  }
  std::string why;
  if (!WriteAutosave(annotation, &why)) PostMessage(state, "autosave failed: " + why);
}

}  // namespace

void AnnotationChanged(AppState* state) {
  if (!state->annotation) return;
  SyncAutosave(state);
  RequestResolve(state, kAnnotateStage);
}

void FrameEditedElsewhere(AppState* state) {
  if (!state->annotation || !state->object) return;
  LabelMeDocument& document = state->annotation->labelme;
  const std::vector<LabelMeShape> before = document.shapes;
  SetFrameShapes(state->object->frame, &document);
  if (SameShapes(before, document.shapes)) return;
  AnnotationChanged(state);  // re-checks the frame, then calibrates (annotate's next)
}

void RestoreEditorAfterUndo(AppState* state) {
  AnnotateData& data = AnnotateState(state);
  CancelGesture(&data.editor, nullptr);
  data.editor.selected_shape = data.editor.selected_vertex = -1;
  data.grabcut.reset();
  if (state->annotation && !data.editor.label.empty()) {
    data.editor.instance = NextFreeInstance(state->annotation->labelme, data.editor.label);
  }
  DefaultLabel(state);
  ReassignOfferedAxes(state);
}

void SaveAnnotationDocument(AppState* state, const std::string& path) {
  if (!state->annotation) throw InputError(path, "", "no annotation open");
  AnnotationDocument& annotation = *state->annotation;
  LabelMeDocument document = annotation.labelme;
  // The image stays found from the new folder.
  if (document.image_data.empty()) {
    const fs::path image = fs::absolute(document.ResolvedImagePath());
    document.image_path =
        fs::relative(image, fs::absolute(fs::path(path)).parent_path()).string();
  }
  AddSolveResults(*state, &document);
  WriteLabelMe(path, document);
  WriteCategoryBeside(*state, path);
  RemoveAutosave(annotation.labelme.path);
  document.path = path;
  annotation.labelme = document;
  annotation.saved_shapes = document.shapes;
  annotation.untitled = false;
  state->annotation_path = path;
  AddRecentFile(state, path);
}

std::vector<AnnotationProblem> AnnotationProblems(const AppState& state) {
  std::vector<AnnotationProblem> problems = AnnotateState(state).problems;
  const CalibrationOutput* calibration = CalibrationResult(state);
  if (!state.annotation || calibration == nullptr) return problems;
  const LabelMeDocument& document = state.annotation->labelme;
  const int origin = FindShape(document, "origin");
  AnnotationProblem problem;
  problem.shape = origin;
  problem.at = MarkerOf(document, origin);
  if (!calibration->usable) {
    problem.message = "calibration: " + calibration->summary.solve.message;
    problems.insert(problems.begin(), problem);
  } else if (const double f = calibration->summary.camera.focal,
                    side = std::max(state.annotation->image->width, state.annotation->image->height);
             f < 0.5 * side || f > 8.0 * side) {
    // A view wider than 90 degrees or narrower than 7 is seldom a photo of an object: the
    // lines that fixed f are likely not parallel in the scene (a detected group can mix
    // directions).
    problem.severity = Severity::kWarning;
    problem.message = "f = " + std::to_string(static_cast<int>(std::lround(f))) + " px (" +
                      ToString(calibration->summary.focal_source) + ") is a " +
                      std::to_string(static_cast<int>(std::lround(2.0 * std::atan(0.5 * side / f) * 180.0 / M_PI))) +
                      " degree view across the image's longer side: are the parallel lines parallel in the scene?";
    problems.push_back(problem);
  } else if (!calibration->summary.focal_determined) {
    problem.severity = Severity::kWarning;
    problem.message = "f is not determined by the annotation (" +
                      ToString(calibration->summary.focal_source) +
                      "): add parallel lines (the line tool, or Detect lines) or circle arcs";
    problems.push_back(problem);
  }
  if (const ProxyFitOutput* fit = ProxyFitResult(state); fit != nullptr && !fit->usable) {
    AnnotationProblem failed;
    failed.message = "the cuboid fit failed (" + fit->brief_report +
                     "): check the frame and the polygons, or see the proxy_fit stage";
    problems.insert(problems.begin(), failed);
  }
  return problems;
}

std::string AnnotationConventions(const CategorySpec* spec) {
  std::string text =
      "The frame: z up; the origin on the ground, at the centre of the object's footprint (when "
      "the feet are hidden, where they stand: the origin must lie on the ground, which OnGround "
      "means); x, y, z right-handed, so seen from above +y is a quarter turn counter-clockwise "
      "from +x. x = 0 is the reflection plane: the two parts of a symmetric pair mirror in it, "
      "instance 1 at -x, instance 2 at +x. Up is the image of (0, 0, 1): it fixes the unit "
      "length, any height works (the top of the seat, of the body). Parallel lines may be any "
      "scene lines parallel to an axis, the object's or others' (a table's edge, floor tiles, "
      "a door frame): far apart in the image is best. A polygon over what hides a part is an "
      "occluder (it only occludes); a part's polygon may include its hidden pixels.";
  if (spec == nullptr) return text;
  const std::string name = spec->name;
  if (name == "chair") {
    text += " Chair: the seat faces -y (the back is at +y). Seen from the front, +x is on your "
            "right (the sitter's left), so instance 1 of a leg pair is the one on your left.";
  } else if (name == "cup") {
    text += " Cup: the handle sticks out along +y; x across it.";
  } else if (name == "toy_plane") {
    text += " Toy plane: the fuselage along y, nose at -y; seen from the nose, +x on your right.";
  } else if (name == "robot") {
    text += " Robot: it faces -y; seen from the front, +x on your right.";
  } else if (name == "lamp") {
    text += " Lamp: round about z; put x and y along any two level directions the photo shows.";
  }
  return text;
}

}  // namespace viewaware::app
