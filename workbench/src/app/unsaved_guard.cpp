#include "app/unsaved_guard.h"

#include <filesystem>
#include <utility>

#include <imgui.h>

#include "app/app_state.h"
#include "app/commands.h"
#include "app/session.h"

namespace viewaware::app {

bool HasUnsavedEdits(const AppState& state) { return state.annotation && state.annotation->modified(); }

void UnlessUnsaved(AppState* state, const std::string& action, std::function<void(AppState*)> then) {
  if (!HasUnsavedEdits(*state)) {
    then(state);
    return;
  }
  state->unsaved = UnsavedQuestion{action, std::move(then)};
}

void AnswerUnsaved(AppState* state, UnsavedAnswer answer) {
  if (!state->unsaved) return;
  UnsavedQuestion question = std::move(*state->unsaved);
  state->unsaved.reset();
  if (answer == UnsavedAnswer::kCancel) return;
  if (answer == UnsavedAnswer::kSave && state->annotation) {  // (closed meanwhile: nothing to save)
    if (state->annotation->untitled) {
      OpenFileDialog(state, "save_annotation");
      PostMessage(state, "choose where to save, then " + question.action + " again");
      return;
    }
    if (!SaveAs(state, "save_annotation", state->annotation->labelme.path)) return;
  }
  question.then(state);
}

void RequestQuit(AppState* state) {
  UnlessUnsaved(state, "quit", [](AppState* s) { s->quit_requested = true; });
}

void DrawUnsavedQuestion(AppState* state) {
  constexpr const char* kTitle = "Unsaved changes###unsaved";
  if (!state->unsaved) return;
  if (!HasUnsavedEdits(*state)) {  // saved or closed meanwhile (a script): nothing to ask
    AnswerUnsaved(state, UnsavedAnswer::kDiscard);
    return;
  }
  if (!ImGui::IsPopupOpen(kTitle)) ImGui::OpenPopup(kTitle);
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal(kTitle, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  const std::string name = std::filesystem::path(state->annotation->labelme.path).filename().string();
  ImGui::Text("%s has unsaved edits.", name.c_str());
  ImGui::Text("Save them before you %s?", state->unsaved->action.c_str());
  // The keys: S saves, D discards, Escape cancels (GLFW's key codes are the capitals).
  const auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false) && !ImGui::GetIO().KeyCtrl; };
  std::optional<UnsavedAnswer> answer;
  if (ImGui::Button("Save (S)") || pressed('S')) answer = UnsavedAnswer::kSave;
  ImGui::SameLine();
  if (ImGui::Button("Discard (D)") || pressed('D')) answer = UnsavedAnswer::kDiscard;
  ImGui::SameLine();
  if (ImGui::Button("Cancel") || pressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
    answer = UnsavedAnswer::kCancel;
  }
  if (answer) {
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    AnswerUnsaved(state, *answer);
    return;
  }
  ImGui::EndPopup();
}

}  // namespace viewaware::app
