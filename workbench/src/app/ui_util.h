// Small ImGui helpers shared by the panels.
#pragma once

#include <imgui.h>

#include <string>

#include "app/app_state.h"
#include "app/undo.h"

namespace viewaware::app {

// A "(?)" marker with a tooltip, after the previous item.
inline void HelpMarker(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 32.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

// After a slider or drag of an option that re-solves: whether to solve now. A mouse drag
// solves live, on each change; a typed value (Ctrl+click, double-click) once, when committed
// (Enter or focus lost), not on every keystroke. The options before the edit go on the undo
// stack when it is committed.
inline bool OptionEdited(AppState* state, bool changed) {
  if (ImGui::IsItemActivated()) state->edit_before = TakeSnapshot(*state);
  if (ImGui::IsItemDeactivatedAfterEdit()) {
    if (state->edit_before) PushUndo(state, *state->edit_before);
    state->edit_before.reset();
    return true;
  }
  return changed && ImGui::IsMouseDown(ImGuiMouseButton_Left) && !ImGui::GetIO().WantTextInput;
}

// A checkbox of an option that re-solves: the options before it go on the undo stack.
inline bool OptionCheckbox(AppState* state, const char* label, bool* value) {
  const EditSnapshot before = TakeSnapshot(*state);
  if (!ImGui::Checkbox(label, value)) return false;
  PushUndo(state, before);
  return true;
}

}  // namespace viewaware::app
