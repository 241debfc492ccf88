#include "app/settings.h"

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/app_state.h"
#include "app/session.h"
#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kMaxRecentFiles = 8;

struct Overlay {
  const char* name;
  bool AppState::*flag;
};
constexpr Overlay kOverlays[] = {{"polygons", &AppState::show_polygons},
                                 {"frame", &AppState::show_frame},
                                 {"contacts", &AppState::show_contacts},
                                 {"cuboids", &AppState::show_cuboids}};

// The settings file as JSON; throws InputError naming it when it is not an object.
json ReadSettings(const std::string& path) {
  json settings;
  try {
    settings = json::parse(ReadFileToString(path));
  } catch (const json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!settings.is_object()) throw InputError(path, "", "expected a JSON object");
  return settings;
}

WindowSize WindowOf(const json& settings) {
  WindowSize window;
  const auto size = settings.find("window");
  if (size != settings.end() && size->is_array() && size->size() == 2 && (*size)[0].is_number_integer() &&
      (*size)[1].is_number_integer()) {
    window.width = (*size)[0].get<int>();
    window.height = (*size)[1].get<int>();
  }
  return window;
}

}  // namespace

WindowSize StoredWindowSize(const std::string& path) {
  std::error_code error;
  if (path.empty() || !fs::exists(path, error)) return {};
  try {
    return WindowOf(ReadSettings(path));
  } catch (const InputError&) {
    return {};  // LoadSettings says why
  }
}

std::string DefaultSettingsPath() {
  const char* config = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  fs::path base;
  if (config != nullptr && config[0] != '\0') {
    base = config;
  } else if (home != nullptr && home[0] != '\0') {
    base = fs::path(home) / ".config";
  } else {
    return "";
  }
  return (base / "viewaware" / "workbench.json").string();
}

WindowSize LoadSettings(AppState* state) {
  WindowSize window;
  const std::string& path = state->settings_path;
  std::error_code error;
  if (path.empty() || !fs::exists(path, error)) return window;
  try {
    const json settings = ReadSettings(path);
    window = WindowOf(settings);
    if (const auto recent = settings.find("recent_files"); recent != settings.end() && recent->is_array()) {
      state->recent_files.clear();
      for (const json& file : *recent) {
        if (file.is_string() && static_cast<int>(state->recent_files.size()) < kMaxRecentFiles) {
          state->recent_files.push_back(file.get<std::string>());
        }
      }
    }
    if (const auto panels = settings.find("panels"); panels != settings.end() && panels->is_object()) {
      for (auto& [name, view] : state->panels) {
        if (const auto shown = panels->find(name); shown != panels->end() && shown->is_boolean()) {
          view.shown = shown->get<bool>();
        }
      }
    }
    if (const auto overlays = settings.find("overlays"); overlays != settings.end() && overlays->is_object()) {
      for (const Overlay& overlay : kOverlays) {
        if (const auto shown = overlays->find(overlay.name); shown != overlays->end() && shown->is_boolean()) {
          state->*overlay.flag = shown->get<bool>();
        }
      }
    }
  } catch (const InputError& e) {
    PostMessage(state, std::string("settings ignored: ") + e.what());
  }
  return window;
}

void SaveSettings(AppState* state) {
  const std::string& path = state->settings_path;
  const WindowSize& window = state->window_size;
  if (path.empty()) return;
  json panels = json::object(), overlays = json::object();
  for (const auto& [name, view] : state->panels) panels[name] = view.shown;
  for (const Overlay& overlay : kOverlays) overlays[overlay.name] = state->*overlay.flag;
  json settings = {{"recent_files", state->recent_files}, {"panels", panels}, {"overlays", overlays}};
  if (window.width > 0 && window.height > 0) settings["window"] = {window.width, window.height};
  try {
    std::error_code error;
    fs::create_directories(fs::path(path).parent_path(), error);
    WriteFileAtomically(path, settings.dump(2) + "\n");
  } catch (const std::exception& e) {
    PostMessage(state, std::string("settings not saved: ") + e.what());
  }
}

}  // namespace viewaware::app
