// Small ImGui helpers shared by the panels.
#pragma once

#include <imgui.h>

#include <string>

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

// A combo over an enum driven by its ToString; returns true when the value changed.
template <typename Enum, int kCount>
bool EnumCombo(const char* label, Enum* value) {
  bool changed = false;
  if (ImGui::BeginCombo(label, ToString(*value))) {
    for (int i = 0; i < kCount; ++i) {
      const Enum candidate = static_cast<Enum>(i);
      if (ImGui::Selectable(ToString(candidate), candidate == *value)) {
        *value = candidate;
        changed = true;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

}  // namespace viewaware::app
