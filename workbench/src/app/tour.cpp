#include "app/tour.h"

#include <imgui.h>

#include "app/panels.h"
#include "app/stage_proxy_fit.h"
#include "viewaware/errors.h"

namespace viewaware::app {
using nlohmann::json;

std::vector<TourStep> ParseTour(const std::string& json_text, const std::string& origin) {
  json document;
  try {
    document = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw InputError(origin, "", std::string("not valid JSON: ") + e.what());
  }
  if (!document.contains("steps") || !document["steps"].is_array()) {
    throw InputError(origin, "steps", "missing: expected {\"steps\": [ ... ]}");
  }
  std::vector<TourStep> steps;
  for (size_t i = 0; i < document["steps"].size(); ++i) {
    const json& s = document["steps"][i];
    const std::string prefix = "steps[" + std::to_string(i) + "]";
    TourStep step;
    for (const char* field : {"title", "text", "reference", "capture"}) {
      if (!s.contains(field) || !s[field].is_string()) {
        throw InputError(origin, prefix + "." + field, "missing: expected a string");
      }
    }
    step.title = s["title"], step.text = s["text"], step.reference = s["reference"];
    step.capture = s["capture"];
    std::string why;
    if (!ValidCaptureName(step.capture, &why)) throw InputError(origin, prefix + ".capture", why);
    const json actions = s.value("actions", json::array());
    for (size_t k = 0; k < actions.size(); ++k) {
      ValidateAction(actions[k], origin, prefix + ".actions[" + std::to_string(k) + "]");
      step.actions_json.push_back(actions[k].dump());
    }
    steps.push_back(step);
  }
  return steps;
}

namespace {

void LoadTour(AppState* state) {
  if (state->tour.steps.empty()) state->tour.steps = ParseTour(EmbeddedTourJson(), "tour.json");
}

}  // namespace

void StartTour(AppState* state) {
  LoadTour(state);
  ResetToPaperWeights(state);  // the steps' text quotes the paper's weights
  state->tour.active = true;
  state->tour.step = 0;
  state->tour.applied_step = -1;
  state->set_shown("tour", true);
}

void ShowTourStep(AppState* state, int index) {
  LoadTour(state);
  state->tour.active = true;
  state->tour.step = std::clamp(index, 0, static_cast<int>(state->tour.steps.size()) - 1);
  state->tour.applied_step = state->tour.step;
  state->set_shown("tour", true);
}

void EndTour(AppState* state) {
  state->tour.active = false;
  state->set_shown("tour", false);
  state->pending_actions.clear();
  // Nothing the steps highlighted stays highlighted.
  state->forced_hovered_bar = state->hovered_bar = -1;
  state->selected_component = state->hovered_component = -1;
}

void PollTour(AppState* state) {
  TourState& tour = state->tour;
  if (!tour.active || tour.step == tour.applied_step || tour.steps.empty()) return;
  tour.applied_step = tour.step;
  state->pending_actions.clear();
  const TourStep& step = tour.steps[tour.step];
  for (size_t k = 0; k < step.actions_json.size(); ++k) {
    state->pending_actions.push_back({json::parse(step.actions_json[k]),
                                      "tour.json: steps[" + std::to_string(tour.step) + "]"});
  }
}

Script TourScript() {
  const std::vector<TourStep> steps = ParseTour(EmbeddedTourJson(), "tour.json");
  Script script;
  script.origin = "tour.json";
  for (size_t i = 0; i < steps.size(); ++i) {
    script.actions.push_back({{"action", "tour_step"}, {"index", static_cast<int>(i)}});
    for (const std::string& action : steps[i].actions_json) script.actions.push_back(json::parse(action));
    script.actions.push_back({{"action", "capture"}, {"name", steps[i].capture}});
  }
  return script;
}

void DrawTourPanel(AppState* state, GpuResources*) {
  TourState& tour = state->tour;
  if (tour.steps.empty()) {
    ImGui::TextDisabled("No tour loaded.");
    return;
  }
  const TourStep& step = tour.steps[tour.step];
  // The text scrolls; Back / Next / End tour stay at the bottom of the panel, in one place
  // whatever the step's length (headless too: the captures show what the window shows).
  ImGui::BeginChild("tour_text", ImVec2(0, -(ImGui::GetFrameHeightWithSpacing() + 4.0f)));
  ImGui::TextDisabled("Step %d of %d", tour.step + 1, static_cast<int>(tour.steps.size()));
  ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.85f, 0.4f, 1.0f));
  ImGui::TextWrapped("%s", step.title.c_str());
  ImGui::PopStyleColor();
  ImGui::Separator();
  ImGui::TextWrapped("%s", step.text.c_str());
  ImGui::Spacing();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("Paper: %s", step.reference.c_str());
  ImGui::PopStyleColor();
  ImGui::EndChild();
  ImGui::Separator();
  // Each button's rectangle goes to state->item_rects (a test checks they stay in view).
  const auto button = [state](const char* label, const char* name, bool enabled) {
    ImGui::BeginDisabled(!enabled);
    const bool pressed = ImGui::Button(label);
    ImGui::EndDisabled();
    const ImVec2 min = ImGui::GetItemRectMin(), size = ImGui::GetItemRectSize();
    state->item_rects[name] = Rect{min.x, min.y, size.x, size.y};
    return pressed;
  };
  const int count = static_cast<int>(tour.steps.size());
  if (button("< Back", "tour_back", tour.step > 0)) --tour.step;
  ImGui::SameLine();
  if (button("Next >", "tour_next", tour.step + 1 < count)) ++tour.step;
  ImGui::SameLine();
  if (button("End tour", "tour_end", true)) EndTour(state);
}

}  // namespace viewaware::app
