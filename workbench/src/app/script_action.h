// One script action as a table entry: its JSON name, how it is validated, how it is applied.
// script.cpp holds the app's actions; a stage adds its own (proxy_fit's "weights",
// calibration's "calibration" and "handle") through StageDescriptor::actions.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace viewaware::app {

struct AppState;
struct ActionEffect;
struct ScriptInput;

// Field checks of one action, each failing with InputError(origin, "actions[i].field", why).
class ActionChecker {
 public:
  ActionChecker(const nlohmann::json& action, const std::string& origin, const std::string& prefix)
      : action_(action), origin_(origin), prefix_(prefix) {}

  const nlohmann::json& action() const { return action_; }
  [[noreturn]] void Fail(const std::string& field, const std::string& reason) const;
  bool Has(const std::string& field) const { return action_.contains(field); }
  void Number(const std::string& field, bool required = false) const;
  void String(const std::string& field, bool required = false) const;
  void Boolean(const std::string& field) const;
  void Stage(const std::string& field, bool required) const;  // a registered stage name
  void Panels(const std::string& field) const;                // an array of panel names

 private:
  const nlohmann::json& action_;
  const std::string& origin_;
  const std::string& prefix_;
};

// What an action's apply works on.
struct ActionContext {
  std::string base_dir;  // relative paths resolve against it
  AppState* state;
  ScriptInput* input;    // script-driven mouse
  ActionEffect* effect;  // frames to wait, capture to take
};

struct ScriptAction {
  const char* name;                                        // the "action" field: "weights"
  void (*validate)(const ActionChecker& check) = nullptr;  // null: no fields
  void (*apply)(const nlohmann::json& action, ActionContext* context) = nullptr;
};

}  // namespace viewaware::app
