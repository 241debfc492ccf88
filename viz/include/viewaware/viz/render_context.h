// Render contexts behind one interface, chosen by name: "glfw" (a window, GL 3.3 core),
// "osmesa" (offscreen, GL 3.3 core through OSMesaCreateContextAttribs) and "egl" (Mesa's EGL
// surfaceless platform). "auto" picks a window when DISPLAY is set and one opens, else egl,
// else osmesa.
//
// GL functions are loaded with glad2 through the context's own getProcAddress, so one binary
// serves all three; MakeCurrent() reloads them when the current context changes. Offscreen
// contexts render into a framebuffer object of the requested size; the window renders into
// its default framebuffer. Capture() returns that target's pixels, top row first.
//
// Dear ImGui runs on every context through ImGuiFrame (imgui_frame.h).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "viewaware/image.h"

namespace viewaware::viz {

enum class ContextKind { kAuto, kGlfw, kOsmesa, kEgl };
const char* ToString(ContextKind kind);  // "auto", "glfw", "osmesa", "egl"
bool ContextKindFromString(const std::string& name, ContextKind* kind);
// The valid names, in the order above.
std::vector<std::string> ContextNames();

struct ContextOptions {
  int width = 1280;                         // framebuffer size, pixels
  int height = 800;
  std::string title = "ViewAware Workbench";  // window title (glfw only)
  bool visible = true;                      // show the window (glfw only)
  bool vsync = true;                        // swap interval 1 (glfw only)

  bool IsValid(std::string* why) const;
};

// A key that went down (GLFW key code), with the modifiers held.
struct KeyPress {
  int key = 0;
  bool ctrl = false, shift = false;
};

class RenderContext {
 public:
  virtual ~RenderContext() = default;

  virtual ContextKind kind() const = 0;
  virtual bool offscreen() const = 0;

  // Makes this context current and (re)loads the GL functions when another context was
  // current before. Every other member that touches GL calls it first.
  virtual void MakeCurrent() = 0;

  // Framebuffer size, pixels.
  virtual int width() const = 0;
  virtual int height() const = 0;
  // Offscreen: reallocates the target. Window: resizes the window.
  virtual void Resize(int width, int height) = 0;

  // Binds the render target, sets the viewport to it and clears it to `rgba` (0..1).
  virtual void BeginFrame(const float clear_rgba[4]) = 0;
  // Window: swaps buffers. Offscreen: glFinish.
  virtual void EndFrame() = 0;

  // Window only: polls events; true once the user asked to close the window.
  virtual bool PollEvents() { return false; }
  // Window only: sleeps until an event arrives or `timeout_s` has passed (an idle window
  // draws nothing and uses no CPU), then handles the events; true once the user asked to
  // close the window. Offscreen: returns false at once.
  virtual bool WaitEvents(double timeout_s) { return (void)timeout_s, false; }
  // Window only: takes back the close the user asked for (the app asks about unsaved work
  // first, and the answer may be Cancel).
  virtual void CancelClose() {}
  // Window only: the keys pressed since the last call. A press and its release can arrive in
  // one batch of events (a fast typist, xdotool): ImGuiFrame replays them so none is lost.
  virtual std::vector<KeyPress> TakeKeyPresses() { return {}; }
  // Window only: the paths of the files dropped on the window since the last call.
  virtual std::vector<std::string> TakeDroppedPaths() { return {}; }
  // Window only: the window's title (the open file).
  virtual void SetTitle(const std::string& title) { (void)title; }
  // Window only: the smallest size the user can resize the window to.
  virtual void SetMinimumSize(int width, int height) { (void)width, (void)height; }

  // The render target's pixels: RGBA (4 channels), top row first.
  Image Capture();

  // "GL_RENDERER | GL_VERSION", e.g. "llvmpipe (LLVM 15.0.6, 256 bits) | 4.5 (Core ...)".
  std::string RendererString();

  // The native handle for backends (GLFWwindow* for glfw, nullptr offscreen).
  virtual void* native_window() const { return nullptr; }
};

// Creates a context by name (see ContextNames()). Returns nullptr and sets `why` when the
// name is unknown ("unknown render context 'x': valid names are auto, glfw, osmesa, egl")
// or the context cannot be created (the platform's reason). Leaves the context current.
std::unique_ptr<RenderContext> CreateRenderContext(const std::string& name,
                                                   const ContextOptions& options,
                                                   std::string* why);

}  // namespace viewaware::viz
