#include "app/script.h"

#include <algorithm>
#include <filesystem>

#include "app/commands.h"
#include "app/panels.h"
#include "app/session.h"
#include "app/tour.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace fs = std::filesystem;
using nlohmann::json;

void ActionChecker::Fail(const std::string& field, const std::string& reason) const {
  throw InputError(origin_, prefix_ + (field.empty() ? "" : "." + field), reason);
}

void ActionChecker::Number(const std::string& field, bool required) const {
  if (!Has(field)) {
    if (required) Fail(field, "missing: expected a number");
    return;
  }
  if (!action_[field].is_number()) Fail(field, "expected a number");
}

void ActionChecker::String(const std::string& field, bool required) const {
  if (!Has(field)) {
    if (required) Fail(field, "missing: expected a string");
    return;
  }
  if (!action_[field].is_string()) Fail(field, "expected a string");
}

void ActionChecker::Boolean(const std::string& field) const {
  if (Has(field) && !action_[field].is_boolean()) Fail(field, "expected true or false");
}

void ActionChecker::Stage(const std::string& field, bool required) const {
  String(field, required);
  if (Has(field) && FindStage(action_[field].get<std::string>()) == nullptr) {
    Fail(field, "unknown stage '" + action_[field].get<std::string>() +
                    "': valid stages are " + StageNames());
  }
}

void ActionChecker::Panels(const std::string& field) const {
  if (!Has(field) || !action_[field].is_array()) Fail(field, "expected an array of panel names");
  for (size_t i = 0; i < action_[field].size(); ++i) {
    const json& name = action_[field][i];
    if (!name.is_string() || FindPanel(name.get<std::string>()) == nullptr) {
      Fail(field + "[" + std::to_string(i) + "]",
           "unknown panel " + name.dump() + ": valid panels are " + PanelNames());
    }
  }
}

namespace {

// ---- Opening and selecting.

void ValidateOpen(const ActionChecker& check) {
  const json& action = check.action();
  check.String("path");
  check.Boolean("demo");
  if (!check.Has("path") && !check.Has("demo")) check.Fail("path", "missing: a path or demo: true");
  check.String("category");
  check.Number("count");
  if (check.Has("count") && (!action["count"].is_number_integer() || action["count"] < 0)) {
    check.Fail("count", "expected an image count >= 0 (0 = the Table 2 sizes)");
  }
}

// A file, a folder (then its first image) or a trace; or the built-in demo.
void ApplyOpen(const json& action, ActionContext* context) {
  AppState* state = context->state;
  context->effect->frames = 2;
  if (action.value("demo", false)) {
    DemoOptions options = state->demo_options;
    options.category = action.value("category", options.category);
    options.count = action.value("count", options.count);
    EnsureDemoDataset(state, options);
    return;
  }
  const fs::path p(action["path"].get<std::string>());
  const std::string path = p.is_absolute() || context->base_dir.empty()
                               ? p.string()
                               : (fs::path(context->base_dir) / p).string();
  if (action.contains("category")) state->category = action["category"].get<std::string>();
  std::error_code error;
  if (OpenPath(state, path) && fs::is_directory(path, error) && !state->dataset.empty()) {
    SelectEntry(state, 0);
  }
}

void ValidateSelect(const ActionChecker& check) {
  const json& action = check.action();
  if (check.Has("image")) {
    if (!action["image"].is_string() && !action["image"].is_number_integer()) {
      check.Fail("image", "expected a stem or an index");
    }
  } else if (check.Has("component")) {
    if (!action["component"].is_string() && !action["component"].is_null()) {
      check.Fail("component", "expected a component name (type#instance) or null");
    }
  } else {
    check.Fail("image", "missing: select needs image or component");
  }
}

// An image of the dataset (stem or index), or a component (name or null).
void ApplySelect(const json& action, ActionContext* context) {
  AppState* state = context->state;
  if (action.contains("image")) {
    const json& image = action["image"];
    const int index =
        image.is_number() ? image.get<int>() : FindEntry(*state, image.get<std::string>());
    if (index < 0 || index >= static_cast<int>(state->dataset.size())) {
      state->errors.push_back("select: no image " + image.dump() + " in the open dataset");
    } else {
      SelectEntry(state, index);
    }
  } else if (action["component"].is_null()) {
    state->selected_component = -1;
  } else {
    state->selected_component =
        FindComponentByName(*state, action["component"].get<std::string>());
    if (state->selected_component < 0) {
      state->errors.push_back("select: no component " + action["component"].dump());
    }
  }
}

// ---- Stages and their cursor.

void ValidateRun(const ActionChecker& check) { check.Stage("stage", true); }

void ApplyRun(const json& action, ActionContext* context) {
  context->state->active_stage = action["stage"].get<std::string>();
  RunStage(context->state, context->state->active_stage);
}

void ValidateStage(const ActionChecker& check) { check.Stage("name", true); }

void ApplyStage(const json& action, ActionContext* context) {
  context->state->active_stage = action["name"].get<std::string>();
  context->state->forced_hovered_bar = context->input->hover_bar = -1;
}

void ValidateIteration(const ActionChecker& check) {
  check.Stage("stage", false);
  if (!check.Has("value")) check.Fail("value", "missing: an integer, \"first\" or \"last\"");
  const json& v = check.action()["value"];
  if (!v.is_number_integer() && !(v.is_string() && (v == "first" || v == "last"))) {
    check.Fail("value", "expected an integer, \"first\" or \"last\"");
  }
}

void ApplyIteration(const json& action, ActionContext* context) {
  AppState* state = context->state;
  const std::string stage = action.value("stage", state->active_stage);
  const json& value = action["value"];
  const int last = static_cast<int>(state->slot(stage).trace.iterations.size()) - 1;
  SetIteration(state, stage, value.is_number() ? value.get<int>() : value == "first" ? 0 : last);
}

void ValidatePlay(const ActionChecker& check) { check.Number("rate"); }

void ApplyPlay(const json& action, ActionContext* context) {
  StageSlot& slot = context->state->active();
  slot.playing = true;
  slot.follow = false;
  if (action.contains("rate")) slot.play_rate = action["rate"].get<float>();
}

// ---- Views.

void ValidateCamera3d(const ActionChecker& check) {
  if (!check.Has("camera")) check.Fail("camera", "missing: an orbit camera object");
  viz::OrbitCamera camera;
  std::string why;
  if (!viz::OrbitCameraFromJson(check.action()["camera"], &camera, &why)) check.Fail("camera", why);
}

void ApplyCamera3d(const json& action, ActionContext* context) {
  std::string why;
  viz::OrbitCameraFromJson(action["camera"], &context->state->orbit, &why);
  context->state->fit_scene_view = context->state->reset_scene_view = false;  // the script's view
}

void ValidatePanels(const ActionChecker& check) { check.Panels("panels"); }

// Showing an inspector tab selects it.
void ApplyShow(const json& action, ActionContext* context) {
  AppState* state = context->state;
  for (const json& name : action["panels"]) {
    const PanelDescriptor* panel = FindPanel(name.get<std::string>());
    state->set_shown(panel->name, true);
    if (panel->place == PanelPlace::kInspectorTab) {
      state->inspector_tab = panel->name;
      state->select_inspector_tab = true;
    }
  }
  context->effect->frames = 2;
}

void ApplyHide(const json& action, ActionContext* context) {
  for (const json& name : action["panels"]) {
    context->state->set_shown(name.get<std::string>(), false);
  }
  context->effect->frames = 2;
}

void ValidateHover(const ActionChecker& check) {
  const json& action = check.action();
  if (check.Has("bar") && !action["bar"].is_number_integer()) {
    check.Fail("bar", "expected an index");
  }
  check.String("component");
  check.String("constraint");
  check.String("involving");
  check.Number("x"), check.Number("y");
  if (check.Has("x") != check.Has("y")) {
    check.Fail(check.Has("x") ? "y" : "x", "missing: hover needs both x and y");
  }
}

// The first residual block of that constraint (involving that component, if given), or -1.
int FindResidualBlock(AppState* state, const std::string& constraint,
                      const std::string& involving) {
  const auto& blocks = state->active().trace.header.residual_blocks;
  for (size_t i = 0; i < blocks.size(); ++i) {
    const auto& c = blocks[i].components;
    if (blocks[i].constraint == constraint &&
        (involving.empty() || std::find(c.begin(), c.end(), involving) != c.end())) {
      return static_cast<int>(i);
    }
  }
  state->errors.push_back("hover: no residual block " + constraint + " " + involving);
  return -1;
}

// A residual bar, a component or a screen point; {} moves the mouse away.
void ApplyHover(const json& action, ActionContext* context) {
  AppState* state = context->state;
  ScriptInput* input = context->input;
  input->hover_bar = -1;
  state->forced_hovered_bar = -1;
  input->input.mouse_x = input->input.mouse_y = -1.0e6f;
  state->hovered_component = -1;
  int bar = action.contains("bar") ? action["bar"].get<int>() : -1;
  if (action.contains("constraint") && bar < 0) {
    bar = FindResidualBlock(state, action["constraint"].get<std::string>(),
                            action.value("involving", std::string()));
  }
  if (bar >= 0) {
    input->hover_bar = bar;
    state->forced_hovered_bar = input->hover_bar;
    context->effect->frames = 2;
  } else if (action.contains("component")) {
    state->selected_component = FindComponentByName(*state, action["component"].get<std::string>());
  } else if (action.contains("x")) {
    input->input.mouse_x = action["x"].get<float>();
    input->input.mouse_y = action["y"].get<float>();
    context->effect->frames = 2;
  }
}

void ValidateFrames(const ActionChecker& check) {
  check.Number("count", true);
  const int count = check.action()["count"].get<int>();
  if (count < 0 || count > 10000) check.Fail("count", "expected 0..10000");
}

void ApplyFrames(const json& action, ActionContext* context) {
  context->effect->frames = action["count"].get<int>();
}

void ValidateTourStep(const ActionChecker& check) { check.Number("index", true); }

void ApplyTourStep(const json& action, ActionContext* context) {
  ShowTourStep(context->state, action["index"].get<int>());
}

void ValidateCapture(const ActionChecker& check) {
  const json& action = check.action();
  check.String("name", true);
  std::string why;
  if (!ValidCaptureName(action["name"].get<std::string>(), &why)) check.Fail("name", why);
  check.String("view");
  if (check.Has("view") && action["view"] != "ui" &&
      FindPanel(action["view"].get<std::string>()) == nullptr) {
    check.Fail("view", "unknown view: \"ui\" or one of " + PanelNames());
  }
}

void ApplyCapture(const json& action, ActionContext* context) {
  context->effect->capture = action["name"].get<std::string>();
  if (action.contains("view") && action["view"] != "ui") {
    context->effect->capture_panel = action["view"].get<std::string>();
  }
  context->effect->frames = 2;
}

void ValidateCommand(const ActionChecker& check) {
  check.String("name", true);
  const std::string name = check.action()["name"].get<std::string>();
  if (FindCommand(name) == nullptr) {
    check.Fail("name", "unknown command '" + name + "': valid commands are " + CommandNames());
  }
}

// A menu command or keyboard shortcut, by name (commands.h); a file dialog it opens stays open.
void ApplyCommand(const json& action, ActionContext* context) {
  RunCommand(context->state, *FindCommand(action["name"].get<std::string>()));
  context->effect->frames = 2;
}

// The app's actions: the document and its stages, then (after the stages' own) the views.
const ScriptAction kDocumentActions[] = {
    {"open", ValidateOpen, ApplyOpen},
    {"select", ValidateSelect, ApplySelect},
    {"run", ValidateRun, ApplyRun},
    {"stage", ValidateStage, ApplyStage},
    {"iteration", ValidateIteration, ApplyIteration},
    {"play", ValidatePlay, ApplyPlay},
};
const ScriptAction kViewActions[] = {
    {"camera3d", ValidateCamera3d, ApplyCamera3d},
    {"show", ValidatePanels, ApplyShow},
    {"hide", ValidatePanels, ApplyHide},
    {"hover", ValidateHover, ApplyHover},
    {"frames", ValidateFrames, ApplyFrames},
    {"tour_step", ValidateTourStep, ApplyTourStep},
    {"capture", ValidateCapture, ApplyCapture},
    {"command", ValidateCommand, ApplyCommand},
};

std::vector<ScriptAction> MakeScriptActions() {
  std::vector<ScriptAction> actions(std::begin(kDocumentActions), std::end(kDocumentActions));
  for (const StageDescriptor& stage : Stages()) {
    actions.insert(actions.end(), stage.actions.begin(), stage.actions.end());
  }
  actions.insert(actions.end(), std::begin(kViewActions), std::end(kViewActions));
  return actions;
}

const ScriptAction* FindAction(const std::string& name) {
  for (const ScriptAction& action : ScriptActions()) {
    if (name == action.name) return &action;
  }
  return nullptr;
}

std::string ActionNames() {
  std::string names;
  for (const ScriptAction& action : ScriptActions()) {
    names += (names.empty() ? "" : ", ") + std::string(action.name);
  }
  return names;
}

}  // namespace

const std::vector<ScriptAction>& ScriptActions() {
  static const std::vector<ScriptAction> actions = MakeScriptActions();
  return actions;
}

bool ValidCaptureName(const std::string& name, std::string* why) {
  const fs::path path(name);
  if (name.empty()) {
    *why = "capture name is empty";
    return false;
  }
  if (path.is_absolute() || name[0] == '/' || name[0] == '\\') {
    *why = "capture name must be relative";
    return false;
  }
  for (const fs::path& part : path) {
    if (part == "..") {
      *why = "capture name must stay inside the output folder (no '..')";
      return false;
    }
  }
  if (path.extension() != ".png") {
    *why = "capture name must end in .png";
    return false;
  }
  return true;
}

void ValidateAction(const json& action, const std::string& origin, const std::string& prefix) {
  ActionChecker check(action, origin, prefix);
  if (!action.is_object()) check.Fail("", "expected an object with an \"action\" field");
  if (!action.contains("action") || !action["action"].is_string()) {
    check.Fail("action", "missing: expected one of " + ActionNames());
  }
  const std::string kind = action["action"].get<std::string>();
  const ScriptAction* entry = FindAction(kind);
  if (entry == nullptr) {
    check.Fail("action", "unknown action '" + kind + "': valid actions are " + ActionNames());
  }
  if (entry->validate) entry->validate(check);
}

Script ParseScript(const std::string& json_text, const std::string& origin,
                   const std::string& base_dir) {
  json document;
  try {
    document = json::parse(json_text);
  } catch (const json::exception& e) {
    throw InputError(origin, "", std::string("not valid JSON: ") + e.what());
  }
  if (!document.is_object() || !document.contains("actions") || !document["actions"].is_array()) {
    throw InputError(origin, "actions", "missing: expected {\"actions\": [ ... ]}");
  }
  Script script;
  script.origin = origin;
  script.base_dir = base_dir;
  for (size_t i = 0; i < document["actions"].size(); ++i) {
    const json& action = document["actions"][i];
    ValidateAction(action, origin, "actions[" + std::to_string(i) + "]");
    script.actions.push_back(action);
  }
  return script;
}

Script LoadScript(const std::string& path) {
  const std::string text = ReadFileToString(path);
  return ParseScript(text, fs::path(path).filename().string(),
                     fs::path(path).parent_path().string());
}

void EnqueueScript(const Script& script, AppState* state) {
  for (size_t i = 0; i < script.actions.size(); ++i) {
    json action = script.actions[i];
    action["__base_dir"] = script.base_dir;
    state->pending_actions.push_back(
        {action, script.origin + ": actions[" + std::to_string(i) + "]"});
  }
}

void UpdateScriptInput(const AppState& state, ScriptInput* input) {
  if (input->hover_bar < 0 || !state.bar_chart_rect.valid() || state.bar_count <= 0) return;
  // The bar chart's plot area (viz/src/plot.cpp margins: left 62, right 10, top 20, bottom 34).
  const Rect& r = state.bar_chart_rect;
  const float left = r.x + 62.0f, width = r.w - 72.0f;
  const float slot = width / static_cast<float>(state.bar_count);
  const int bar = std::min(input->hover_bar, state.bar_count - 1);
  input->input.mouse_x = left + (bar + 0.5f) * slot;
  input->input.mouse_y = r.y + 20.0f + 0.5f * (r.h - 54.0f);
}

ActionEffect ApplyAction(const json& action, const std::string& base_dir, AppState* state,
                         ScriptInput* input) {
  ActionEffect effect;
  ActionContext context{base_dir, state, input, &effect};
  FindAction(action["action"].get<std::string>())->apply(action, &context);
  return effect;
}

}  // namespace viewaware::app
