// Small ImGui helpers shared by the panels.
#pragma once

#include <imgui.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include "app/app_state.h"
#include "app/undo.h"
#include "text_format.h"

namespace viewaware::app {

// A "(?)" marker with a tooltip, after the previous item. With `state` and `name`, its
// rectangle goes to state->item_rects[name] and, while hovered, its text to
// state->item_tooltips[name] (for tests).
inline void HelpMarker(const char* text, AppState* state = nullptr, const char* name = nullptr) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  const bool record = state != nullptr && name != nullptr;
  if (record) {
    const ImVec2 min = ImGui::GetItemRectMin(), size = ImGui::GetItemRectSize();
    state->item_rects[name] = Rect{min.x, min.y, size.x, size.y};
  }
  if (ImGui::IsItemHovered()) {
    if (record) state->item_tooltips[name] = text;
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 32.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

// ImGui::TextDisabled, wrapped to the panel.
inline void TextDisabledWrapped(const char* format, ...) IM_FMTARGS(1);
inline void TextDisabledWrapped(const char* format, ...) {
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  va_list args;
  va_start(args, format);
  ImGui::TextWrappedV(format, args);
  va_end(args);
  ImGui::PopStyleColor();
}


// The width of the HelpMarker drawn after an item.
inline float HelpMarkerWidth() {
  return ImGui::CalcTextSize("(?)").x + ImGui::GetStyle().ItemSpacing.x;
}

// Fields of a line laid out left to right, a field that does not fit starting a new line:
// in a narrow panel the line wraps between fields, never inside a number (ImGui's own
// wrapping breaks after a '.'). A field wider than the panel wraps at its spaces. `reserve`:
// room kept after the last field, e.g. HelpMarkerWidth() when a HelpMarker follows.
inline void FlowText(const std::vector<std::string>& fields, float reserve = 0.0f) {
  const float right = ImGui::GetWindowContentRegionMax().x;  // window-local
  const float gap = ImGui::CalcTextSize("  ").x;
  for (size_t i = 0; i < fields.size(); ++i) {
    const bool last = i + 1 == fields.size();
    const float width = ImGui::CalcTextSize(fields[i].c_str()).x + (last ? reserve : 0.0f);
    if (i > 0) {
      ImGui::SameLine(0.0f, gap);
      if (ImGui::GetCursorPosX() + width > right) ImGui::NewLine();
    }
    ImGui::PushTextWrapPos(std::max(right - (last ? reserve : 0.0f), ImGui::GetCursorPosX() + gap));
    ImGui::TextUnformatted(fields[i].c_str());
    ImGui::PopTextWrapPos();
  }
}

// The width a table cell's text has at the cursor: its column's, or the window's rest.
inline float TableCellRoom() {
  return std::min(ImGui::GetContentRegionAvail().x,
                  ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x - ImGui::GetCursorScreenPos().x);
}

// The width of the widest space-separated word of `text` (what wrapped text needs).
inline float WidestWord(const std::string& text) {
  float widest = 0.0f;
  for (size_t begin = 0; begin < text.size();) {
    const size_t end = std::min(text.find(' ', begin), text.size());
    widest = std::max(widest, ImGui::CalcTextSize(text.data() + begin, text.data() + end).x);
    begin = end + 1;
  }
  return widest;
}

// A table cell's text. Counted in state->table_cells, and in state->clipped_cells when the
// cell (or the window) is too narrow for it: a test can tell that every cell is readable.
inline void TableCellText(AppState* state, const char* text,
                          const ImVec4& color = ImGui::GetStyleColorVec4(ImGuiCol_Text)) {
  const float room = TableCellRoom();
  ++state->table_cells;
  if (ImGui::CalcTextSize(text).x > room + 0.5f) ++state->clipped_cells;
  ImGui::TextColored(color, "%s", text);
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
