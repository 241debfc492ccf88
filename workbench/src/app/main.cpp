// workbench [FILE.json | DIR | TRACE.jsonl]           GUI; nothing = the built-in demo
// workbench --headless --script S.json --out DIR [--backend osmesa|egl] [--size WxH]
// workbench --headless --tour --out DIR               the guided tour, one PNG per step
// workbench --distortion K1,K2,P1,P2,K3 ...            the lens's distortion (as `viewaware`)
// workbench --tour                                    the guided tour in a window
// workbench --script S.json --frames N --screenshot out.png    scripted window session
// Exit codes: 0 success, 1 the run failed (e.g. no context), 2 bad input or usage.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "app/script.h"
#include "app/session.h"
#include "app/stage_calibration.h"
#include "app/tour.h"
#include "app/workbench.h"
#include "cli/distortion.h"
#include "viewaware/errors.h"

namespace {

namespace app = viewaware::app;
using app::Workbench;

struct CommandLine {
  std::string input, script_path, out_dir, backend = "auto", size = "1280x800", demo_dir;
  std::string screenshot, category, state_out;
  bool headless = false, tour = false, no_autosave = false, size_given = false;
  int frames = 0;
  int width = 0, height = 0;  // parsed from size
  std::array<double, 5> distortion{};  // --distortion: the calibration panel's, from the start
};

bool ParseSize(const std::string& text, int* width, int* height) {
  return std::sscanf(text.c_str(), "%dx%d", width, height) == 2 && *width >= 320 &&
         *height >= 240 && *width <= 8192 && *height <= 8192;
}

// Parses and checks the options; returns an exit code when the program should stop now.
std::optional<int> ParseCommandLine(int argc, char** argv, CommandLine* c) {
  CLI::App cli("ViewAware Workbench: step through every iteration of every energy optimisation",
               "workbench");
  cli.add_option("input", c->input, "An annotation (.json), a dataset folder or a trace (.jsonl)");
  cli.add_flag("--headless", c->headless, "Render offscreen (osmesa or egl); needs --out");
  cli.add_option("--script", c->script_path, "A JSON script of UI actions (see script.h)");
  cli.add_option("--out", c->out_dir, "Folder for captures (headless) and Save capture");
  cli.add_option("--backend", c->backend, "Render context: auto, glfw, osmesa, egl");
  cli.add_option("--size", c->size, "Framebuffer size WxH")->default_str("1280x800");
  cli.add_flag("--tour", c->tour, "Run the guided tour (headless: one PNG per step into --out)");
  cli.add_option("--frames", c->frames, "Window mode: render this many frames, then exit");
  cli.add_option("--screenshot", c->screenshot, "Window mode: write the last frame's framebuffer");
  cli.add_option("--category", c->category,
                 "The category of every opened annotation (a built-in name or a spec file), "
                 "instead of the category.json beside it");
  viewaware::cli::AddDistortionOption(&cli, &c->distortion,
                                      "every annotation opened is undistorted before it is "
                                      "calibrated (the calibration panel's distortion)");
  cli.add_option("--state-out", c->state_out,
                 "On exit, write the options, messages and solve count as JSON (for tests)");
  cli.add_flag("--no-autosave", c->no_autosave,
               "Neither write <annotation>.autosave while edits are unsaved nor offer one back "
               "(a folder other sessions share)");
  cli.add_option("--demo-dir", c->demo_dir,
                 "Where the built-in demo dataset lives or is generated");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;
  }
  c->size_given = cli.count("--size") > 0;
  if (!ParseSize(c->size, &c->width, &c->height)) {
    std::cerr << "workbench: --size: expected WxH (320x240 .. 8192x8192), got '" << c->size
              << "'\n";
    return 2;
  }
  if (c->headless && c->out_dir.empty()) {
    std::cerr << "workbench: --headless needs --out DIR\n";
    return 2;
  }
  if (c->headless && c->script_path.empty() && !c->tour) {
    std::cerr << "workbench: --headless needs --script S.json or --tour\n";
    return 2;
  }
  if (c->headless && c->backend == "auto") c->backend = "egl";
  // A window without --size opens at the size it last had (settings.h).
  if (!c->headless && !c->size_given) {
    const app::WindowSize stored = app::StoredWindowSize(app::DefaultSettingsPath());
    if (stored.width >= 320 && stored.height >= 240 && stored.width <= 8192 && stored.height <= 8192) {
      c->width = stored.width, c->height = stored.height;
    }
  }
  // Without --headless the workbench is a window: an offscreen context would run unseen
  // (forever, without --frames) and say nothing.
  if (!c->headless && c->backend == "auto") c->backend = "glfw";
  if (!c->headless && c->backend != "glfw") {
    std::cerr << "workbench: --backend " << c->backend
              << " draws offscreen: add --headless (with --script S.json or --tour, and --out DIR)\n";
    return 2;
  }
  return std::nullopt;
}

// The render context and the app; null (with the reason on stderr) when none can be made.
std::unique_ptr<Workbench> CreateWorkbench(const CommandLine& c) {
  app::WorkbenchOptions options;
  options.backend = c.backend;
  options.width = c.width;
  options.height = c.height;
  options.headless = c.headless;
  options.demo_dir = c.demo_dir;
  options.capture_dir = c.out_dir;
  options.autosave = !c.no_autosave;
  std::string why;
  std::unique_ptr<Workbench> workbench = Workbench::Create(options, &why);
  if (!workbench && c.headless && c.backend == "egl") {
    // EGL unavailable: fall back to OSMesa (Mesa < 25.1).
    options.backend = "osmesa";
    workbench = Workbench::Create(options, &why);
  }
  if (!workbench && !c.headless) {
    std::cerr << "workbench: cannot open a window (" << why
              << "); for offscreen captures run with --headless --script S.json --out DIR\n";
  } else if (!workbench) {
    std::cerr << "workbench: cannot create the render context: " << why << "\n";
  }
  return workbench;
}

int RunHeadless(const CommandLine& c, const app::Script& script, Workbench* workbench) {
  app::EnqueueScript(script, &workbench->state());
  std::string why;
  const int written = workbench->RunQueuedActions(c.out_dir, &why);
  if (written < 0) {
    std::cerr << "workbench: " << why << "\n";
    return 2;
  }
  std::cerr << "workbench: wrote " << written << " capture(s) into " << c.out_dir << "\n";
  if (!c.state_out.empty()) app::WriteStateReport(c.state_out, *workbench);
  return 0;
}

int RunWindow(const CommandLine& c, const app::Script& script, Workbench* workbench) {
  if (c.tour) {
    app::StartTour(&workbench->state());
  } else {
    app::EnqueueScript(script, &workbench->state());
  }
  for (int frame = 0; c.frames <= 0 || frame < c.frames; ++frame) {
    // An interactive window waits for input when nothing moves; --frames N draws N frames.
    if (workbench->ShouldClose(/*wait=*/c.frames <= 0)) break;
    const bool last = c.frames > 0 && frame == c.frames - 1;
    workbench->Frame(last && !c.screenshot.empty());
  }
  app::SaveSettings(&workbench->state());
  if (!c.state_out.empty()) app::WriteStateReport(c.state_out, *workbench);
  if (c.screenshot.empty()) return 0;
  std::string error;
  const std::filesystem::path path(c.screenshot);
  if (!app::WriteCapture(path.parent_path().empty() ? "." : path.parent_path().string(),
                         path.filename().string(), workbench->last_capture(), &error)) {
    std::cerr << "workbench: --screenshot: " << error << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine c;
  if (const std::optional<int> code = ParseCommandLine(argc, argv, &c)) return *code;
  // Validate the script before any context exists: a malformed script is a usage error.
  app::Script script;
  try {
    if (!c.script_path.empty()) script = app::LoadScript(c.script_path);
    if (c.tour && c.headless) script = app::TourScript();
  } catch (const viewaware::InputError& e) {
    std::cerr << "workbench: " << e.what() << "\n";
    return 2;
  }
  std::unique_ptr<Workbench> workbench = CreateWorkbench(c);
  if (!workbench) return 1;
  app::AppState& state = workbench->state();
  if (!c.headless) {
    state.settings_path = app::DefaultSettingsPath();
    app::LoadSettings(&state);
  }
  state.category = c.category;
  app::CalibrationState(&state).options.distortion = c.distortion;
  workbench->SetMinimumSize(std::min(app::kMinimumWidth, c.width),
                            std::min(app::kMinimumHeight, c.height));
  if (!c.input.empty()) {
    // A folder opens its first image; a file (annotation, spec, model, trace) opens itself.
    if (app::OpenPath(&state, c.input) && std::filesystem::is_directory(c.input) &&
        !state.dataset.empty() && !state.object) {
      app::SelectEntry(&state, 0);
    }
  } else if (script.actions.empty() && !c.tour) {
    app::EnsureDemoDataset(&state);  // no argument: the built-in demo
  }
  return c.headless ? RunHeadless(c, script, workbench.get())
                    : RunWindow(c, script, workbench.get());
}
