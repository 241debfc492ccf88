// The annotate stage's script actions: the editor driven by a script exactly as the mouse
// drives it (the same Press / MoveTo / Release / Key calls), so a scripted session writes the
// same LabelMe file as a session by hand.
//
//   annotate  [category] [solve] [tool] [label] [instance] [axis: "x"|"y"|"z"] [snap] [pick: px]
//             [select: shape index | null] [detect_lines: true] [add_detected: "x"|"y"|"z"]
//             [clicks: [[x, y], ...]] [click: [x, y]] [double_click: true]
//             [drag: {from: [x, y], to: [x, y]}] [press | move | release: [x, y]]
//             [modifier: "shift"|"ctrl"] (of the presses: GrabCut strokes)
//             [key: "enter"|"escape"|"delete"|"backspace"] [hover: [x, y] | null]
//             [grabcut: [x0, y0, x1, y1]] [relabel: {label, instance}] [reorder: "front"|"back"]
//             [flip_axis: "x"|"y"]
//             applied in that order; points in image pixels; solve: calibrate and fit after
//             each edit (live re-solve, the panel's "solve after each edit")
//   autosave  restore: true | false          the offered autosave: restore it, or discard it
//   save      path                           Save annotation as (relative to the script)
#include <filesystem>

#include "app/app_state.h"
#include "app/commands.h"
#include "app/script.h"
#include "app/session.h"
#include "app/stage_annotate.h"
#include "viewaware/errors.h"

namespace viewaware::app {

namespace {
namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kScriptPickPx = 5.0;  // image pixels

bool IsPoint(const json& value) {
  return value.is_array() && value.size() == 2 && value[0].is_number() && value[1].is_number();
}

Eigen::Vector2d PointOf(const json& value) {
  return {value[0].get<double>(), value[1].get<double>()};
}

void CheckPoint(const ActionChecker& check, const std::string& field) {
  if (check.Has(field) && !IsPoint(check.action()[field])) check.Fail(field, "expected [x, y] in image pixels");
}

void CheckAxis(const ActionChecker& check, const std::string& field, const char* valid) {
  check.String(field);
  if (!check.Has(field)) return;
  const std::string axis = check.action()[field].get<std::string>();
  if (axis.size() != 1 || std::string(valid).find(axis[0]) == std::string::npos) {
    check.Fail(field, "expected one of \"" + std::string(valid) + "\" as a letter, got '" + axis + "'");
  }
}

void ValidateEvents(const ActionChecker& check) {
  const json& action = check.action();
  for (const char* field : {"click", "press", "move", "release"}) CheckPoint(check, field);
  if (check.Has("hover") && !action["hover"].is_null()) CheckPoint(check, "hover");
  if (check.Has("clicks")) {
    if (!action["clicks"].is_array()) check.Fail("clicks", "expected an array of [x, y]");
    for (size_t i = 0; i < action["clicks"].size(); ++i) {
      if (!IsPoint(action["clicks"][i])) check.Fail("clicks[" + std::to_string(i) + "]", "expected [x, y]");
    }
  }
  if (check.Has("drag") && !(action["drag"].is_object() && IsPoint(action["drag"].value("from", json())) &&
                              IsPoint(action["drag"].value("to", json())))) {
    check.Fail("drag", "expected {\"from\": [x, y], \"to\": [x, y]}");
  }
  check.Boolean("double_click");
  check.String("modifier");
  if (check.Has("modifier") && action["modifier"] != "shift" && action["modifier"] != "ctrl") {
    check.Fail("modifier", "expected \"shift\" (a stroke over the part) or \"ctrl\" (over what is not)");
  }
  check.String("key");
  if (check.Has("key")) {
    const std::string key = action["key"].get<std::string>();
    if (key != "enter" && key != "escape" && key != "delete" && key != "backspace") {
      check.Fail("key", "unknown key '" + key + "': valid are enter, escape, delete, backspace");
    }
  }
}

void ValidateAnnotate(const ActionChecker& check) {
  const json& action = check.action();
  check.String("category");
  check.String("tool");
  AnnotateTool tool;
  if (check.Has("tool") && !AnnotateToolFromString(action["tool"].get<std::string>(), &tool)) {
    check.Fail("tool", "unknown tool '" + action["tool"].get<std::string>() + "': valid are " +
                           AnnotateToolNames());
  }
  check.String("label");
  check.Number("instance");
  CheckAxis(check, "axis", "xyz");
  CheckAxis(check, "add_detected", "xyz");
  CheckAxis(check, "flip_axis", "xy");
  check.Boolean("snap");
  check.Boolean("solve");
  check.Boolean("detect_lines");
  check.Number("pick");
  if (check.Has("select") && !action["select"].is_null() && !action["select"].is_number_integer()) {
    check.Fail("select", "expected a shape index or null");
  }
  ValidateEvents(check);
  if (check.Has("grabcut")) {
    const json& box = action["grabcut"];
    bool ok = box.is_array() && box.size() == 4;
    for (size_t i = 0; ok && i < 4; ++i) ok = box[i].is_number();
    if (!ok) check.Fail("grabcut", "expected [x0, y0, x1, y1] in image pixels");
  }
  if (check.Has("relabel") && !(action["relabel"].is_object() && action["relabel"].contains("label") &&
                                 action["relabel"]["label"].is_string())) {
    check.Fail("relabel", "expected {\"label\": name, \"instance\": n}");
  }
  check.String("reorder");
  if (check.Has("reorder") && action["reorder"] != "front" && action["reorder"] != "back") {
    check.Fail("reorder", "expected \"front\" or \"back\"");
  }
}

int AxisOf(const json& value) { return value.get<std::string>()[0] - 'x'; }

// The editor's settings of an action, before its events.
void ApplySettings(const json& action, AppState* state, AnnotateEditor* editor) {
  if (action.contains("category")) {
    try {
      state->spec = LoadCategorySpec(action["category"].get<std::string>());
      editor->label.clear();
      DefaultLabel(state);
      AnnotationChanged(state);
    } catch (const InputError& e) {
      state->errors.push_back(std::string("annotate: ") + e.what());
    }
  }
  if (action.contains("solve")) state->live_resolve = action["solve"].get<bool>();
  if (action.contains("tool")) {
    AnnotateTool tool = AnnotateTool::kSelect;
    AnnotateToolFromString(action["tool"].get<std::string>(), &tool);
    SetTool(editor, tool, &state->annotation->labelme);
  }
  if (action.contains("label")) {
    editor->label = action["label"].get<std::string>();
    editor->instance = NextFreeInstance(state->annotation->labelme, editor->label);
  }
  if (action.contains("instance")) editor->instance = action["instance"].get<int>();
  if (action.contains("axis")) editor->axis = AxisOf(action["axis"]);
  if (action.contains("snap")) editor->snap = action["snap"].get<bool>();
  if (action.contains("select")) {
    editor->selected_shape = action["select"].is_null() ? -1 : action["select"].get<int>();
    editor->selected_vertex = -1;
  }
  if (action.value("detect_lines", false)) DetectLinesForEditor(state);
  if (action.contains("add_detected")) AddDetectedLines(state, AxisOf(action["add_detected"]));
}

void ApplyEvents(const json& action, AppState* state, AnnotateEditor* editor, double pick) {
  LabelMeDocument* document = &state->annotation->labelme;
  const std::string modifier_name = action.value("modifier", std::string());
  const PressModifier modifier = modifier_name == "shift"  ? PressModifier::kShift
                                 : modifier_name == "ctrl" ? PressModifier::kCtrl
                                                           : PressModifier::kNone;
  const auto click = [&](const Eigen::Vector2d& at) {
    HandleEdit(state, Press(editor, document, at, pick, modifier));
    const EditResult released = Release(editor, document, at);
    HandleEdit(state, released);
    RunGrabCutOf(state, released);
  };
  for (const json& point : action.value("clicks", json::array())) click(PointOf(point));
  if (action.contains("click")) click(PointOf(action["click"]));
  if (action.value("double_click", false)) HandleEdit(state, DoubleClick(editor, document, pick));
  if (action.contains("drag")) {
    const Eigen::Vector2d from = PointOf(action["drag"]["from"]), to = PointOf(action["drag"]["to"]);
    HandleEdit(state, Press(editor, document, from, pick, modifier));
    HandleEdit(state, MoveTo(editor, document, 0.5 * (from + to)));
    const EditResult released = Release(editor, document, to);
    HandleEdit(state, released);
    RunGrabCutOf(state, released);
  }
  if (action.contains("press")) HandleEdit(state, Press(editor, document, PointOf(action["press"]), pick, modifier));
  if (action.contains("move")) HandleEdit(state, MoveTo(editor, document, PointOf(action["move"])));
  if (action.contains("release")) {
    const EditResult released = Release(editor, document, PointOf(action["release"]));
    HandleEdit(state, released);
    RunGrabCutOf(state, released);
  }
  if (action.contains("key")) {
    const std::string key = action["key"].get<std::string>();
    const EditKey edit = key == "enter"    ? EditKey::kEnter
                         : key == "escape" ? EditKey::kEscape
                         : key == "delete" ? EditKey::kDelete
                                           : EditKey::kBackspace;
    HandleEdit(state, Key(editor, document, edit));
  }
}

void ApplyAnnotate(const json& action, ActionContext* context) {
  AppState* state = context->state;
  if (!state->annotation) {
    state->errors.push_back("annotate: no annotation or photo is open");
    return;
  }
  state->active_stage = kAnnotateStage;
  AnnotateEditor* editor = &AnnotateState(state).editor;
  ApplySettings(action, state, editor);
  ApplyEvents(action, state, editor, action.value("pick", kScriptPickPx));
  if (action.contains("hover")) {
    editor->hover = action["hover"].is_null() ? std::nullopt : std::optional<Eigen::Vector2d>(PointOf(action["hover"]));
  }
  LabelMeDocument* document = &state->annotation->labelme;
  if (action.contains("grabcut")) {
    const json& b = action["grabcut"];
    RunGrabCut(state, {Eigen::Vector2d(b[0].get<double>(), b[1].get<double>()),
                       Eigen::Vector2d(b[2].get<double>(), b[3].get<double>())});
  }
  if (action.contains("relabel")) {
    const json& r = action["relabel"];
    const std::string label = r["label"].get<std::string>();
    HandleEdit(state, Relabel(editor, document, label, r.value("instance", NextFreeInstance(*document, label))));
  }
  if (action.contains("reorder")) HandleEdit(state, Reorder(editor, document, action["reorder"] == "front"));
  if (action.contains("flip_axis")) HandleEdit(state, FlipAxis(document, AxisOf(action["flip_axis"])));
}

void ValidateAutosave(const ActionChecker& check) {
  if (!check.Has("restore") || !check.action()["restore"].is_boolean()) {
    check.Fail("restore", "missing: expected true (restore the autosave) or false (discard it)");
  }
}

void ApplyAutosave(const json& action, ActionContext* context) {
  if (!AnnotateState(*context->state).offered_autosave) {
    context->state->errors.push_back("autosave: no autosave is offered");
    return;
  }
  RestoreAutosave(context->state, action["restore"].get<bool>());
}

void ValidateSave(const ActionChecker& check) { check.String("path", true); }

void ApplySave(const json& action, ActionContext* context) {
  const fs::path p(action["path"].get<std::string>());
  const std::string path = p.is_absolute() || context->base_dir.empty()
                               ? p.string()
                               : (fs::path(context->base_dir) / p).string();
  SaveAs(context->state, "save_annotation", path);
}

}  // namespace

std::vector<ScriptAction> AnnotateScriptActions() {
  return {{"annotate", ValidateAnnotate, ApplyAnnotate},
          {"autosave", ValidateAutosave, ApplyAutosave},
          {"save", ValidateSave, ApplySave}};
}

}  // namespace viewaware::app
