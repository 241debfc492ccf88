// The workbench's commands: each is a menu item (its shortcut shown beside it), most have a
// keyboard shortcut, and a script runs any by name ({"action": "command", "name": "undo"}).
#pragma once

#include <string>
#include <vector>

namespace viewaware::app {

struct AppState;

struct Command {
  const char* name;      // for scripts: "undo"
  const char* label;     // the menu text: "Undo"
  const char* shortcut;  // shown in the menu: "Ctrl+Z" ("" = none)
  int key;               // GLFW key code (letters are their ASCII capitals), 0 = none
  bool ctrl, shift;
  void (*run)(AppState* state);
  bool (*enabled)(const AppState& state) = nullptr;  // null = always
};

const std::vector<Command>& Commands();
const Command* FindCommand(const std::string& name);  // by name, or null
std::string CommandNames();                           // comma-separated, for messages
// Runs it when enabled.
void RunCommand(AppState* state, const Command& command);
// A menu item for the command (label, shortcut, greyed out when disabled).
void CommandMenuItem(AppState* state, const char* name);
// Per frame: runs the commands whose keys went down (not while a text field has the keys).
void HandleShortcuts(AppState* state);

// The file dialog (ui.cpp): open or save `kind` (annotation, dataset, trace, capture,
// plot_png, plot_csv, save_annotation, save_trace).
void OpenFileDialog(AppState* state, const std::string& kind);
// What the dialog's Save button does with the chosen path; false with an error reported.
bool SaveAs(AppState* state, const std::string& kind, const std::string& path);
// Where the dialog proposes to save `kind`: the capture folder, else the annotation's.
std::string SuggestedPath(const AppState& state, const std::string& kind);
// Remembers a path in the recent files (most recent first, at most 8).
void AddRecentFile(AppState* state, const std::string& path);

}  // namespace viewaware::app
