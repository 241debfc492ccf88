#include "viewaware/viz/imgui_frame.h"

#include "gl.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <cassert>

namespace viewaware::viz {

ImGuiFrame::ImGuiFrame(RenderContext* context, const ImGuiFrameOptions& options)
    : context_(context), options_(options) {
  assert(context_ != nullptr && "ImGuiFrame needs a render context");
  context_->MakeCurrent();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  imgui_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(imgui_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  if (options_.dark_style) {
    ImGui::StyleColorsDark();
  } else {
    ImGui::StyleColorsLight();
  }
  if (!context_->offscreen() && context_->native_window() != nullptr) {
    ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow*>(context_->native_window()), true);
    glfw_backend_ = true;
  }
  ImGui_ImplOpenGL3_Init("#version 330 core");
  if (previous != nullptr) ImGui::SetCurrentContext(previous);
}

ImGuiFrame::~ImGuiFrame() {
  context_->MakeCurrent();
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_Shutdown();
  if (glfw_backend_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext(imgui_);
}

void ImGuiFrame::BeginFrame(int width, int height, const InputState& input) {
  assert(!in_frame_ && "ImGuiFrame::BeginFrame called twice without EndFrame");
  context_->MakeCurrent();
  ImGui::SetCurrentContext(imgui_);
  ImGui_ImplOpenGL3_NewFrame();
  if (glfw_backend_) {
    ImGui_ImplGlfw_NewFrame();
    ReplayKeyPresses();
  } else {
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
    io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
    io.DeltaTime = options_.delta_time_s;
    io.MousePos = ImVec2(input.mouse_x, input.mouse_y);
    for (int i = 0; i < 3; ++i) io.MouseDown[i] = input.mouse_down[i];
    io.MouseWheel = input.wheel;
    io.KeyCtrl = input.key_ctrl;
    io.KeyShift = input.key_shift;
  }
  ImGui::NewFrame();
  in_frame_ = true;
}

// A key pressed and released within one batch of events is down for one frame (ImGui 1.86
// reads key state, not key events), then up again at the next; one such press a frame, with
// its own modifiers (Ctrl+Z then Q in one batch is not Ctrl+Q). A key whose press still waits
// its turn stays up until then, even when held: else, pressed while earlier presses replay,
// it would be read with their modifiers (Ctrl+A replaying as Q goes down was Ctrl+Q: the
// random-input test's workbench quit by itself).
void ImGuiFrame::ReplayKeyPresses() {
  ImGuiIO& io = ImGui::GetIO();
  auto* window = static_cast<GLFWwindow*>(context_->native_window());
  const int count = IM_ARRAYSIZE(io.KeysDown);
  // Last frame's replayed keys as they are now: up, or still held.
  for (int key : replayed_keys_) io.KeysDown[key] = glfwGetKey(window, key) == GLFW_PRESS;
  replayed_keys_.clear();
  for (const KeyPress& press : context_->TakeKeyPresses()) {
    if (press.key >= 0 && press.key < count) pending_keys_.push_back(press);
  }
  bool ctrl = false, shift = false;
  if (!pending_keys_.empty()) {
    const KeyPress press = pending_keys_.front();
    pending_keys_.pop_front();
    io.KeysDown[press.key] = true;
    replayed_keys_.push_back(press.key);
    ctrl = press.ctrl, shift = press.shift;
  }
  for (const KeyPress& waiting : pending_keys_) {
    if (replayed_keys_.empty() || waiting.key != replayed_keys_.front()) {
      io.KeysDown[waiting.key] = false;
    }
  }
  const bool held_ctrl = io.KeysDown[GLFW_KEY_LEFT_CONTROL] || io.KeysDown[GLFW_KEY_RIGHT_CONTROL];
  const bool held_shift = io.KeysDown[GLFW_KEY_LEFT_SHIFT] || io.KeysDown[GLFW_KEY_RIGHT_SHIFT];
  io.KeyCtrl = replayed_keys_.empty() ? held_ctrl : ctrl;
  io.KeyShift = replayed_keys_.empty() ? held_shift : shift;
}

void ImGuiFrame::EndFrame() {
  assert(in_frame_ && "ImGuiFrame::EndFrame called without BeginFrame");
  context_->MakeCurrent();
  ImGui::SetCurrentContext(imgui_);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  in_frame_ = false;
}

}  // namespace viewaware::viz
