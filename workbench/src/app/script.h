// Scripts: JSON files of UI actions, run by the headless mode, the window test and the tour.
//
//   {"actions": [ {"action": "open", "path": "chairs/chair_01.json"}, ... ]}
//
// Actions (fields in brackets are optional):
//   open        path (relative to the script's folder) | demo: true   open file / folder / trace
//               [category, count]: with demo, only that part of the demo dataset; else
//               category is the opened annotation's or photo's (as --category); a photo
//               (PNG, JPEG) opens as a new annotation in the annotate stage
//   select      image: stem or index | component: name or null
//   run         stage: calibration | proxy_fit | conjoin | em     runs it (to the end, headless)
//   stage       name: calibration | proxy_fit | conjoin | em      makes it the active stage
//   iteration   value: integer | "first" | "last"  [stage]        moves the cursor
//   play        [rate]: iterations per second                     starts Play
//   weights     [fit] [unary] [pair] [constraints: {On: false, ...}]   re-solves when live
//   calibration [focal_prior] [focal_prior_weight] [hold_focal]   re-calibrates when live
//   handle      name: origin | up | axis_x | axis_y | axis_z, to: [x, y] (image pixels)
//               moves a frame handle as a drag-and-release would
//   compose     [contact] [scale] [translation] [size] (weights, clamped to 0.001..100) [colour]
//               [direct] [hold_base]                               re-composites when live
//   pick        type, from: stem or path | null (the base's own)   swaps a component in
//   compose_view [view: composite | before_colour | warp] [component: name] [bfs_steps: n |
//               "all"] [targets] [slot_points] [bfs] [ghosts_beside]
//   bn          [candidate: index | "chosen"] [hover_image: index | stem | null]
//               the BN stage (stage_em.h): the candidate in the slot, the heat map row shown
//   gallery     [viewpoint: cluster | "all"] [count: 1..64]     re-synthesises the gallery
//   gallery_open index                                           opens that object in conjoin
//   camera3d    camera: {target, distance, yaw_deg, pitch_deg, fov_y_deg}
//   show, hide  panels: [names]  (dataset, image, scene3d, solver, energy, residuals,
//               parameters, calibration, conjoin, colour, gallery, cpts, tour); showing a
//               tab selects it
//   hover       bar: index | constraint: name [involving: component] | component: name
//               | x, y (screen pixels) | {} to clear
//   frames      count: frames to render before the next action
//   tour_step   index                                             shows that tour step
//   capture     name: relative .png path inside --out  [view: "ui" or a panel name]
//   command     name: a menu command / shortcut of commands.h (undo, redo, fit_view, ...)
//   annotate, autosave, save   the annotate stage's (annotate_script.cpp)
// A malformed script fails before anything runs, naming the action and the field:
//   "tour.json: actions[3].name: capture name must be relative".
// Each action is one ScriptAction (script_action.h): the app's in script.cpp, a stage's
// ("weights", "calibration", "handle") in its StageDescriptor; stage names come from the
// registry.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/app_state.h"
#include "app/script_action.h"
#include "viewaware/viz/imgui_frame.h"

namespace viewaware::app {

struct Script {
  std::string origin;    // the file name, for messages
  std::string base_dir;  // relative "open" paths resolve against it
  std::vector<nlohmann::json> actions;
};

// Parses and validates. Throws InputError(origin, "actions[i].field", reason).
Script ParseScript(const std::string& json_text, const std::string& origin,
                   const std::string& base_dir);
Script LoadScript(const std::string& path);
// Validates one action; `field_prefix` is e.g. "actions[3]". Throws InputError.
void ValidateAction(const nlohmann::json& action, const std::string& origin,
                    const std::string& field_prefix);

// A capture file name must be relative, inside the output folder (no ".."), and a .png.
bool ValidCaptureName(const std::string& name, std::string* why);

// Queues the script's actions on the state (the frame loop applies them in order, waiting
// for running solves first).
void EnqueueScript(const Script& script, AppState* state);

// What the frame loop must do after an action.
struct ActionEffect {
  int frames = 1;                        // frames to render before the next action
  std::optional<std::string> capture;    // file name (relative to --out)
  std::optional<std::string> capture_panel;  // crop to a panel (its name); none = the whole UI
};

// Script-driven input (hover), applied to each offscreen frame.
struct ScriptInput {
  viz::InputState input;
  int hover_bar = -1;  // keep the mouse over this bar of the residual chart
};

// Every action, in the order error messages list them.
const std::vector<ScriptAction>& ScriptActions();

// Applies one validated action. Runtime failures (a missing file) go to state->errors.
ActionEffect ApplyAction(const nlohmann::json& action, const std::string& base_dir,
                         AppState* state, ScriptInput* input);

// Moves the mouse of `input` over bar `hover_bar` of the last frame's bar chart.
void UpdateScriptInput(const AppState& state, ScriptInput* input);

}  // namespace viewaware::app
