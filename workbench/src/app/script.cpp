#include "app/script.h"

#include <filesystem>

#include "app/session.h"
#include "app/tour.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::string>& ActionNames() {
  static const std::vector<std::string> names = {
      "open",   "select", "run",      "stage", "iteration", "play",      "weights",
      "calibration", "handle", "camera3d", "show", "hide", "hover", "frames", "tour_step",
      "capture"};
  return names;
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

class Checker {
 public:
  Checker(const json& action, const std::string& origin, const std::string& prefix)
      : action_(action), origin_(origin), prefix_(prefix) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const {
    throw InputError(origin_, prefix_ + (field.empty() ? "" : "." + field), reason);
  }
  bool Has(const std::string& field) const { return action_.contains(field); }
  void Number(const std::string& field, bool required = false) const {
    if (!Has(field)) {
      if (required) Fail(field, "missing: expected a number");
      return;
    }
    if (!action_[field].is_number()) Fail(field, "expected a number");
  }
  void String(const std::string& field, bool required = false) const {
    if (!Has(field)) {
      if (required) Fail(field, "missing: expected a string");
      return;
    }
    if (!action_[field].is_string()) Fail(field, "expected a string");
  }
  void Boolean(const std::string& field) const {
    if (Has(field) && !action_[field].is_boolean()) Fail(field, "expected true or false");
  }
  void Stage(const std::string& field, bool required) const {
    String(field, required);
    StageKind kind;
    if (Has(field) && !StageKindFromString(action_[field].get<std::string>(), &kind)) {
      Fail(field, "unknown stage '" + action_[field].get<std::string>() +
                      "': valid stages are calibration, proxy_fit");
    }
  }
  void Panels(const std::string& field) const {
    if (!Has(field) || !action_[field].is_array()) Fail(field, "expected an array of panel names");
    for (size_t i = 0; i < action_[field].size(); ++i) {
      const json& name = action_[field][i];
      Panel panel;
      if (!name.is_string() || !PanelFromString(name.get<std::string>(), &panel)) {
        Fail(field + "[" + std::to_string(i) + "]",
             "unknown panel " + name.dump() + ": valid panels are " + PanelNames());
      }
    }
  }

 private:
  const json& action_;
  const std::string& origin_;
  const std::string& prefix_;
};

}  // namespace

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
  Checker check(action, origin, prefix);
  if (!action.is_object()) check.Fail("", "expected an object with an \"action\" field");
  if (!action.contains("action") || !action["action"].is_string()) {
    check.Fail("action", "missing: expected one of " + Join(ActionNames()));
  }
  const std::string kind = action["action"].get<std::string>();
  if (std::find(ActionNames().begin(), ActionNames().end(), kind) == ActionNames().end()) {
    check.Fail("action", "unknown action '" + kind + "': valid actions are " + Join(ActionNames()));
  }
  if (kind == "open") {
    check.String("path");
    check.Boolean("demo");
    if (!check.Has("path") && !check.Has("demo")) check.Fail("path", "missing: a path or demo: true");
    check.String("category");
    check.Number("count");
    if (check.Has("count") && (!action["count"].is_number_integer() || action["count"] < 0)) {
      check.Fail("count", "expected an image count >= 0 (0 = the Table 2 sizes)");
    }
  } else if (kind == "select") {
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
  } else if (kind == "run") {
    check.Stage("stage", true);
  } else if (kind == "stage") {
    check.Stage("name", true);
  } else if (kind == "iteration") {
    check.Stage("stage", false);
    if (!check.Has("value")) check.Fail("value", "missing: an integer, \"first\" or \"last\"");
    const json& v = action["value"];
    if (!v.is_number_integer() && !(v.is_string() && (v == "first" || v == "last"))) {
      check.Fail("value", "expected an integer, \"first\" or \"last\"");
    }
  } else if (kind == "play") {
    check.Number("rate");
  } else if (kind == "weights") {
    check.Number("fit"), check.Number("unary"), check.Number("pair");
    for (const char* w : {"fit", "unary", "pair"}) {
      if (check.Has(w) && action[w].get<double>() < 0.0) check.Fail(w, "a weight must be >= 0");
    }
    if (check.Has("constraints")) {
      if (!action["constraints"].is_object()) check.Fail("constraints", "expected an object");
      for (const auto& [name, value] : action["constraints"].items()) {
        ConstraintType type;
        if (!ConstraintTypeFromString(name, &type)) {
          check.Fail("constraints." + name,
                     "unknown constraint: valid are GlobReflection, OnGround, Symmetry, On, Side");
        }
        if (!value.is_boolean()) check.Fail("constraints." + name, "expected true or false");
      }
    }
  } else if (kind == "calibration") {
    check.Number("focal_prior"), check.Number("focal_prior_weight"), check.Boolean("hold_focal");
  } else if (kind == "handle") {
    check.String("name", true);
    const std::string name = action["name"].get<std::string>();
    if (name != "origin" && name != "up" && name != "axis_x" && name != "axis_y" &&
        name != "axis_z") {
      check.Fail("name", "unknown handle '" + name + "': valid are origin, up, axis_x, axis_y, axis_z");
    }
    if (!check.Has("to") || !action["to"].is_array() || action["to"].size() != 2 ||
        !action["to"][0].is_number() || !action["to"][1].is_number()) {
      check.Fail("to", "expected [x, y] in image pixels");
    }
  } else if (kind == "camera3d") {
    if (!check.Has("camera")) check.Fail("camera", "missing: an orbit camera object");
    viz::OrbitCamera camera;
    std::string why;
    if (!viz::OrbitCameraFromJson(action["camera"], &camera, &why)) check.Fail("camera", why);
  } else if (kind == "show" || kind == "hide") {
    check.Panels("panels");
  } else if (kind == "hover") {
    if (check.Has("bar") && !action["bar"].is_number_integer()) check.Fail("bar", "expected an index");
    check.String("component");
    check.String("constraint");
    check.String("involving");
    check.Number("x"), check.Number("y");
    if (check.Has("x") != check.Has("y")) check.Fail(check.Has("x") ? "y" : "x", "missing: hover needs both x and y");
  } else if (kind == "frames") {
    check.Number("count", true);
    const int count = action["count"].get<int>();
    if (count < 0 || count > 10000) check.Fail("count", "expected 0..10000");
  } else if (kind == "tour_step") {
    check.Number("index", true);
  } else if (kind == "capture") {
    check.String("name", true);
    std::string why;
    if (!ValidCaptureName(action["name"].get<std::string>(), &why)) check.Fail("name", why);
    check.String("view");
    if (check.Has("view") && action["view"] != "ui") {
      Panel panel;
      if (!PanelFromString(action["view"].get<std::string>(), &panel)) {
        check.Fail("view", "unknown view: \"ui\" or one of " + PanelNames());
      }
    }
  }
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
  const std::string kind = action["action"].get<std::string>();
  const auto resolve = [&](const std::string& path) {
    const fs::path p(path);
    return p.is_absolute() || base_dir.empty() ? p.string() : (fs::path(base_dir) / p).string();
  };
  if (kind == "open") {
    if (action.value("demo", false)) {
      DemoOptions options = state->demo_options;
      options.category = action.value("category", options.category);
      options.count = action.value("count", options.count);
      EnsureDemoDataset(state, options);
    } else {
      const std::string path = resolve(action["path"].get<std::string>());
      std::error_code error;
      if (OpenPath(state, path) && fs::is_directory(path, error) && !state->dataset.empty()) {
        SelectEntry(state, 0);
      }
    }
    effect.frames = 2;
  } else if (kind == "select") {
    if (action.contains("image")) {
      const json& image = action["image"];
      const int index = image.is_number() ? image.get<int>() : FindEntry(*state, image.get<std::string>());
      if (index < 0 || index >= static_cast<int>(state->dataset.size())) {
        state->errors.push_back("select: no image " + image.dump() + " in the open dataset");
      } else {
        SelectEntry(state, index);
      }
    } else if (action["component"].is_null()) {
      state->selected_component = -1;
    } else {
      state->selected_component = FindComponentByName(*state, action["component"].get<std::string>());
      if (state->selected_component < 0) {
        state->errors.push_back("select: no component " + action["component"].dump());
      }
    }
  } else if (kind == "run") {
    StageKind stage;
    StageKindFromString(action["stage"].get<std::string>(), &stage);
    state->active_stage = stage;
    RunStage(state, stage);
  } else if (kind == "stage") {
    StageKindFromString(action["name"].get<std::string>(), &state->active_stage);
    state->forced_hovered_bar = input->hover_bar = -1;
  } else if (kind == "iteration") {
    StageKind stage = state->active_stage;
    if (action.contains("stage")) StageKindFromString(action["stage"].get<std::string>(), &stage);
    const json& value = action["value"];
    const int last = static_cast<int>(state->slot(stage).trace.iterations.size()) - 1;
    const int iteration = value.is_number() ? value.get<int>() : value == "first" ? 0 : last;
    SetIteration(state, stage, iteration);
  } else if (kind == "play") {
    StageSlot& slot = state->active();
    slot.playing = true;
    slot.follow = false;
    if (action.contains("rate")) slot.play_rate = action["rate"].get<float>();
  } else if (kind == "weights") {
    ProxyFitOptions& o = state->proxy_fit_options;
    o.fit_weight = action.value("fit", o.fit_weight);
    o.unary_weight = action.value("unary", o.unary_weight);
    o.pair_weight = action.value("pair", o.pair_weight);
    if (action.contains("constraints")) {
      for (const auto& [name, value] : action["constraints"].items()) {
        ConstraintType type;
        ConstraintTypeFromString(name, &type);
        const bool on = value.get<bool>();
        switch (type) {
          case ConstraintType::kGlobReflection: o.glob_reflection = on; break;
          case ConstraintType::kOnGround: o.on_ground = on; break;
          case ConstraintType::kSymmetry: o.symmetry = on; break;
          case ConstraintType::kOn: o.on = on; break;
          case ConstraintType::kSide: o.side = on; break;
        }
      }
    }
    if (state->live_resolve && state->camera) RequestResolve(state, StageKind::kProxyFit);
  } else if (kind == "calibration") {
    CalibrationOptions& o = state->calibration_options;
    o.focal_prior = action.value("focal_prior", o.focal_prior);
    o.focal_prior_weight = action.value("focal_prior_weight", o.focal_prior_weight);
    o.hold_focal = action.value("hold_focal", o.hold_focal);
    state->calibration_panel.valley_dirty = true;
    if (state->live_resolve && state->object) RequestResolve(state, StageKind::kCalibration);
  } else if (kind == "handle") {
    if (!state->object) {
      state->errors.push_back("handle: no annotation is open");
    } else {
      CoordinateFrame& frame = state->object->frame;
      const Eigen::Vector2d to(action["to"][0].get<double>(), action["to"][1].get<double>());
      const std::string name = action["name"].get<std::string>();
      if (name == "origin") {
        for (Segment2d& axis : frame.axes) {
          if ((axis.from - frame.origin).norm() < 0.5) axis.from = to;
        }
        frame.origin = to;
      } else if (name == "up") {
        frame.up = to;
      } else {
        frame.axes[name.back() - 'x'].to = to;
      }
      state->calibration_panel.valley_dirty = true;
      if (state->live_resolve) RequestResolve(state, StageKind::kCalibration);
    }
  } else if (kind == "camera3d") {
    std::string why;
    viz::OrbitCameraFromJson(action["camera"], &state->orbit, &why);
  } else if (kind == "show" || kind == "hide") {
    for (const json& name : action["panels"]) {
      Panel panel;
      PanelFromString(name.get<std::string>(), &panel);
      state->shown[static_cast<int>(panel)] = kind == "show";
      if (kind == "show" && (panel == Panel::kResiduals || panel == Panel::kParameters ||
                             panel == Panel::kCalibration)) {
        state->inspector_tab = panel == Panel::kResiduals ? 0 : panel == Panel::kParameters ? 1 : 2;
        state->select_inspector_tab = true;
      }
    }
    effect.frames = 2;
  } else if (kind == "hover") {
    input->hover_bar = -1;
    state->forced_hovered_bar = -1;
    input->input.mouse_x = input->input.mouse_y = -1.0e6f;
    state->hovered_component = -1;
    int bar = action.contains("bar") ? action["bar"].get<int>() : -1;
    if (action.contains("constraint")) {
      // The first residual block of that constraint (involving that component, if given).
      const auto& blocks = state->active().trace.header.residual_blocks;
      const std::string constraint = action["constraint"].get<std::string>();
      const std::string involving = action.value("involving", std::string());
      for (size_t i = 0; i < blocks.size() && bar < 0; ++i) {
        const auto& c = blocks[i].components;
        if (blocks[i].constraint == constraint &&
            (involving.empty() || std::find(c.begin(), c.end(), involving) != c.end())) {
          bar = static_cast<int>(i);
        }
      }
      if (bar < 0) state->errors.push_back("hover: no residual block " + constraint + " " + involving);
    }
    if (bar >= 0) {
      input->hover_bar = bar;
      state->forced_hovered_bar = input->hover_bar;
      effect.frames = 2;
    } else if (action.contains("component")) {
      state->selected_component = FindComponentByName(*state, action["component"].get<std::string>());
    } else if (action.contains("x")) {
      input->input.mouse_x = action["x"].get<float>();
      input->input.mouse_y = action["y"].get<float>();
      effect.frames = 2;
    }
  } else if (kind == "frames") {
    effect.frames = action["count"].get<int>();
  } else if (kind == "tour_step") {
    ShowTourStep(state, action["index"].get<int>());
  } else if (kind == "capture") {
    effect.capture = action["name"].get<std::string>();
    if (action.contains("view") && action["view"] != "ui") {
      Panel panel;
      PanelFromString(action["view"].get<std::string>(), &panel);
      effect.capture_panel = panel;
    }
    effect.frames = 2;
  }
  return effect;
}

}  // namespace viewaware::app
