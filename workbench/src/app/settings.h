// What a window session keeps across restarts (issue 30 item 3): the recent files, which
// panels and overlays are shown, and the window's size, as JSON in
// $XDG_CONFIG_HOME/viewaware/workbench.json (~/.config when XDG_CONFIG_HOME is unset).
// Headless sessions neither read nor write it (a capture must not depend on the user's
// settings); a window session reads it at start and writes it when the recent files change
// and at exit. A file that cannot be read is reported once and ignored, never fatal.
#pragma once

#include <string>

namespace viewaware::app {

struct AppState;

struct WindowSize {
  int width = 0, height = 0;  // 0: none stored
};

// $XDG_CONFIG_HOME/viewaware/workbench.json, or ~/.config/...; "" without either variable.
std::string DefaultSettingsPath();

// The window size stored in the file at `path` (zeros when none or unreadable): read before
// the window exists.
WindowSize StoredWindowSize(const std::string& path);
// Reads state->settings_path into `state` (recent files, panels shown, overlays) and returns
// the window size stored. A missing file is no settings; a broken one posts "settings
// ignored: PATH: reason".
WindowSize LoadSettings(AppState* state);
// Writes them with state.window_size (atomically); a failure posts "settings not saved: ...".
// Nothing when state.settings_path is "".
void SaveSettings(AppState* state);

}  // namespace viewaware::app
