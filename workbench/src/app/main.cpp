// workbench [FILE.json | DIR | TRACE.jsonl]           GUI; nothing = the built-in demo
// workbench --headless --script S.json --out DIR [--backend osmesa|egl] [--size WxH]
// workbench --headless --tour --out DIR               the guided tour, one PNG per step
// workbench --tour                                    the guided tour in a window
// workbench --script S.json --frames N --screenshot out.png    scripted window session
// Exit codes: 0 success, 1 the run failed (e.g. no context), 2 bad input or usage.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "app/script.h"
#include "app/session.h"
#include "app/tour.h"
#include "app/workbench.h"
#include "viewaware/errors.h"

namespace {

using viewaware::app::Workbench;

bool ParseSize(const std::string& text, int* width, int* height) {
  return std::sscanf(text.c_str(), "%dx%d", width, height) == 2 && *width >= 320 &&
         *height >= 240 && *width <= 8192 && *height <= 8192;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli("ViewAware Workbench: step through every iteration of every energy optimisation",
               "workbench");
  std::string input, script_path, out_dir, backend = "auto", size = "1280x800", demo_dir;
  std::string screenshot;
  bool headless = false, tour = false;
  int frames = 0;
  cli.add_option("input", input, "An annotation (.json), a dataset folder or a trace (.jsonl)");
  cli.add_flag("--headless", headless, "Render offscreen (osmesa or egl); needs --out");
  cli.add_option("--script", script_path, "A JSON script of UI actions (see script.h)");
  cli.add_option("--out", out_dir, "Folder for captures (headless) and Save capture");
  cli.add_option("--backend", backend, "Render context: auto, glfw, osmesa, egl");
  cli.add_option("--size", size, "Framebuffer size WxH")->default_str("1280x800");
  cli.add_flag("--tour", tour, "Run the guided tour (headless: one PNG per step into --out)");
  cli.add_option("--frames", frames, "Window mode: render this many frames, then exit");
  cli.add_option("--screenshot", screenshot, "Window mode: write the last frame's framebuffer");
  cli.add_option("--demo-dir", demo_dir, "Where the built-in demo dataset lives or is generated");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;
  }
  int width = 0, height = 0;
  if (!ParseSize(size, &width, &height)) {
    std::cerr << "workbench: --size: expected WxH (320x240 .. 8192x8192), got '" << size << "'\n";
    return 2;
  }
  if (headless && out_dir.empty()) {
    std::cerr << "workbench: --headless needs --out DIR\n";
    return 2;
  }
  if (headless && script_path.empty() && !tour) {
    std::cerr << "workbench: --headless needs --script S.json or --tour\n";
    return 2;
  }
  if (headless && backend == "auto") backend = "egl";

  // Validate the script before any context exists: a malformed script is a usage error.
  viewaware::app::Script script;
  try {
    if (!script_path.empty()) script = viewaware::app::LoadScript(script_path);
    if (tour && headless) script = viewaware::app::TourScript();
  } catch (const viewaware::InputError& e) {
    std::cerr << "workbench: " << e.what() << "\n";
    return 2;
  }

  viewaware::app::WorkbenchOptions options;
  options.backend = backend;
  options.width = width;
  options.height = height;
  options.headless = headless;
  options.demo_dir = demo_dir;
  options.capture_dir = out_dir;
  std::string why;
  std::unique_ptr<Workbench> workbench = Workbench::Create(options, &why);
  if (!workbench && headless && backend == "egl") {
    // EGL unavailable: fall back to OSMesa (Mesa < 25.1).
    options.backend = "osmesa";
    workbench = Workbench::Create(options, &why);
  }
  if (!workbench) {
    std::cerr << "workbench: cannot create the render context: " << why << "\n";
    return 1;
  }
  viewaware::app::AppState& state = workbench->state();

  if (!input.empty()) {
    if (viewaware::app::OpenPath(&state, input) && !state.dataset.empty() && !state.object) {
      viewaware::app::SelectEntry(&state, 0);
    }
  } else if (script.actions.empty() && !tour) {
    viewaware::app::EnsureDemoDataset(&state);  // no argument: the built-in demo
  }

  if (headless) {
    viewaware::app::EnqueueScript(script, &state);
    const int written = workbench->RunQueuedActions(out_dir, &why);
    if (written < 0) {
      std::cerr << "workbench: " << why << "\n";
      return 2;
    }
    std::cerr << "workbench: wrote " << written << " capture(s) into " << out_dir << "\n";
    return 0;
  }

  if (tour) {
    viewaware::app::StartTour(&state);
  } else {
    viewaware::app::EnqueueScript(script, &state);
  }
  for (int frame = 0; frames <= 0 || frame < frames; ++frame) {
    if (workbench->ShouldClose()) break;
    const bool last = frames > 0 && frame == frames - 1;
    workbench->Frame(last && !screenshot.empty());
  }
  if (!screenshot.empty()) {
    std::string error;
    const std::filesystem::path path(screenshot);
    if (!viewaware::app::WriteCapture(path.parent_path().empty() ? "." : path.parent_path().string(),
                                      path.filename().string(), workbench->last_capture(), &error)) {
      std::cerr << "workbench: --screenshot: " << error << "\n";
      return 2;
    }
  }
  return 0;
}
