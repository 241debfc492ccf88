// Dear ImGui on any RenderContext. Each ImGuiFrame owns its ImGui context and the OpenGL3
// backend's objects for one render context (the backend keeps per-context state, so several
// render contexts in one process each get their own ImGuiFrame).
//
// In a window the GLFW backend feeds input; offscreen the caller feeds the display size, a
// fixed delta time and the input state, so frames are deterministic (no clock is read).
// The built-in font (ProggyClean) is used; no imgui.ini is read or written.
#pragma once

#include <deque>
#include <vector>

#include "viewaware/viz/render_context.h"

struct ImGuiContext;

namespace viewaware::viz {

// Input for one offscreen frame, in framebuffer pixels (ignored in a window).
struct InputState {
  float mouse_x = -1.0e6f;  // outside the display: no hover
  float mouse_y = -1.0e6f;
  bool mouse_down[3] = {false, false, false};  // left, right, middle
  float wheel = 0.0f;       // vertical wheel steps, positive = away from the user
  bool key_ctrl = false;
  bool key_shift = false;
};

struct ImGuiFrameOptions {
  float delta_time_s = 1.0f / 60.0f;  // offscreen frames advance by this much
  bool dark_style = true;             // ImGui::StyleColorsDark, else Light
};

class ImGuiFrame {
 public:
  // `context` must outlive this object.
  explicit ImGuiFrame(RenderContext* context, const ImGuiFrameOptions& options = {});
  ~ImGuiFrame();
  ImGuiFrame(const ImGuiFrame&) = delete;
  ImGuiFrame& operator=(const ImGuiFrame&) = delete;

  // Makes the render context and this ImGui context current and starts an ImGui frame of
  // `width` x `height` (offscreen; a window uses its own size and input).
  void BeginFrame(int width, int height, const InputState& input = {});
  // Renders ImGui's draw data into the currently bound framebuffer.
  void EndFrame();

  ImGuiContext* imgui_context() const { return imgui_; }
  // Key presses not yet replayed (window): the caller draws frames until there are none.
  bool input_pending() const { return !pending_keys_.empty(); }

 private:
  void ReplayKeyPresses();

  RenderContext* context_;
  ImGuiFrameOptions options_;
  ImGuiContext* imgui_ = nullptr;
  bool glfw_backend_ = false;
  bool in_frame_ = false;
  std::vector<int> replayed_keys_;  // held down for one frame after an early release
  std::deque<KeyPress> pending_keys_;  // presses still to replay, one a frame
};

}  // namespace viewaware::viz
