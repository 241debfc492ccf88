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

}  // namespace viewaware::app
