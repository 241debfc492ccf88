#include "viewaware/viz/render_context.h"

// glad first: it provides the GL declarations for everything below.
#include "gl.h"

#define GLFW_INCLUDE_NONE
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "osmesa_backend.h"

namespace viewaware::viz {

namespace {

GLADapiproc OsmesaLoad(const char* name) {
  return reinterpret_cast<GLADapiproc>(internal::OsmesaGetProc(name));
}
GLADapiproc EglLoad(const char* name) {
  return reinterpret_cast<GLADapiproc>(eglGetProcAddress(name));
}
GLADapiproc GlfwLoad(const char* name) {
  return reinterpret_cast<GLADapiproc>(glfwGetProcAddress(name));
}

std::string JoinedNames() {
  std::string joined;
  for (const std::string& name : ContextNames()) {
    if (!joined.empty()) joined += ", ";
    joined += name;
  }
  return joined;
}

void ClearTarget(const float clear_rgba[4]) {
  glDisable(GL_SCISSOR_TEST);
  glClearColor(clear_rgba[0], clear_rgba[1], clear_rgba[2], clear_rgba[3]);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
}

// Shared by osmesa and egl: a framebuffer object is the render target.
class OffscreenContext : public RenderContext {
 public:
  bool offscreen() const override { return true; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  void Resize(int width, int height) override {
    MakeCurrent();
    width_ = width;
    height_ = height;
    target_.Resize(width, height);
  }
  void BeginFrame(const float clear_rgba[4]) override {
    MakeCurrent();
    glBindFramebuffer(GL_FRAMEBUFFER, target_.framebuffer);
    glViewport(0, 0, width_, height_);
    ClearTarget(clear_rgba);
  }
  void EndFrame() override {
    MakeCurrent();
    glFinish();
  }

 protected:
  int width_ = 0;
  int height_ = 0;
  internal::FramebufferTarget target_;
};

class OsmesaContext final : public OffscreenContext {
 public:
  ~OsmesaContext() override {
    if (handle_ != nullptr) {
      MakeCurrent();
      target_.Release();
      internal::ForgetGlOwner(this);
      internal::OsmesaDestroy(handle_);
    }
  }
  bool Init(const ContextOptions& options, std::string* why) {
    handle_ = internal::OsmesaCreate(why);
    if (handle_ == nullptr) return false;
    internal::ForgetGlOwner(this);
    if (!internal::LoadGlFor(this, OsmesaLoad)) {
      if (why) *why = "osmesa: glad could not load GL 3.3 through OSMesaGetProcAddress";
      return false;
    }
    Resize(options.width, options.height);
    return true;
  }
  ContextKind kind() const override { return ContextKind::kOsmesa; }
  void MakeCurrent() override {
    internal::OsmesaMakeCurrent(handle_);
    internal::LoadGlFor(this, OsmesaLoad);
  }

 private:
  internal::OsmesaHandle* handle_ = nullptr;
};

class EglContext final : public OffscreenContext {
 public:
  ~EglContext() override {
    if (context_ != EGL_NO_CONTEXT) {
      MakeCurrent();
      target_.Release();
      internal::ForgetGlOwner(this);
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
    }
    // The display is shared by every EGL context of the process and not terminated: Mesa
    // reference-counts nothing here, and eglTerminate would pull contexts from under others.
  }
  bool Init(const ContextOptions& options, std::string* why) {
    const char* extensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (extensions == nullptr || std::strstr(extensions, "EGL_MESA_platform_surfaceless") ==
                                     nullptr) {
      if (why) *why = "egl: the EGL_MESA_platform_surfaceless extension is not available";
      return false;
    }
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display == nullptr) {
      if (why) *why = "egl: eglGetPlatformDisplayEXT is missing";
      return false;
    }
    display_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
      if (why) *why = "egl: cannot initialise the surfaceless display";
      return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      if (why) *why = "egl: eglBindAPI(EGL_OPENGL_API) failed";
      return false;
    }
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE,
                                        EGL_OPENGL_BIT,   EGL_RED_SIZE,    8,
                                        EGL_GREEN_SIZE,   8,               EGL_BLUE_SIZE,
                                        8,                EGL_ALPHA_SIZE,  8,
                                        EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(display_, config_attributes, &config, 1, &count) || count < 1) {
      if (why) *why = "egl: no RGBA8 OpenGL config on the surfaceless display";
      return false;
    }
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (context_ == EGL_NO_CONTEXT) {
      if (why) *why = "egl: eglCreateContext failed for GL 3.3 core";
      return false;
    }
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      if (why) *why = "egl: eglMakeCurrent without a surface failed";
      return false;
    }
    internal::ForgetGlOwner(this);
    if (!internal::LoadGlFor(this, EglLoad)) {
      if (why) *why = "egl: glad could not load GL 3.3 through eglGetProcAddress";
      return false;
    }
    Resize(options.width, options.height);
    return true;
  }
  ContextKind kind() const override { return ContextKind::kEgl; }
  void MakeCurrent() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
    internal::LoadGlFor(this, EglLoad);
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

class GlfwContext final : public RenderContext {
 public:
  ~GlfwContext() override {
    if (window_ != nullptr) {
      internal::ForgetGlOwner(this);
      glfwDestroyWindow(window_);
    }
  }
  // GLFW's own description of its last error ("X11: The DISPLAY environment variable is
  // missing"), or "".
  static std::string LastGlfwError() {
    const char* description = nullptr;
    glfwGetError(&description);
    return description != nullptr ? std::string(": ") + description : std::string();
  }

  bool Init(const ContextOptions& options, std::string* why) {
    if (!glfwInit()) {
      if (why) *why = "glfw: glfwInit failed" + LastGlfwError();
      return false;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
    window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr,
                               nullptr);
    if (window_ == nullptr) {
      if (why) *why = "glfw: cannot open a GL 3.3 core window" + LastGlfwError();
      return false;
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(options.vsync ? 1 : 0);
    // Installed before ImGui's backend, which chains to it.
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* window, int key, int, int action, int mods) {
      if (action != GLFW_PRESS) return;
      auto* self = static_cast<GlfwContext*>(glfwGetWindowUserPointer(window));
      self->presses_.push_back(
          {key, (mods & GLFW_MOD_CONTROL) != 0, (mods & GLFW_MOD_SHIFT) != 0});
    });
    glfwSetDropCallback(window_, [](GLFWwindow* window, int count, const char** paths) {
      auto* self = static_cast<GlfwContext*>(glfwGetWindowUserPointer(window));
      for (int i = 0; i < count; ++i) self->dropped_.emplace_back(paths[i]);
    });
    internal::ForgetGlOwner(this);
    if (!internal::LoadGlFor(this, GlfwLoad)) {
      if (why) *why = "glfw: glad could not load GL 3.3 through glfwGetProcAddress";
      return false;
    }
    return true;
  }
  ContextKind kind() const override { return ContextKind::kGlfw; }
  bool offscreen() const override { return false; }
  void MakeCurrent() override {
    glfwMakeContextCurrent(window_);
    internal::LoadGlFor(this, GlfwLoad);
  }
  int width() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
  }
  int height() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
  }
  void Resize(int width, int height) override { glfwSetWindowSize(window_, width, height); }
  void BeginFrame(const float clear_rgba[4]) override {
    MakeCurrent();
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width(), height());
    ClearTarget(clear_rgba);
  }
  void EndFrame() override {
    MakeCurrent();
    glfwSwapBuffers(window_);
  }
  bool PollEvents() override {
    glfwPollEvents();
    return glfwWindowShouldClose(window_) != 0;
  }
  bool WaitEvents(double timeout_s) override {
    glfwWaitEventsTimeout(std::max(1e-3, timeout_s));
    return glfwWindowShouldClose(window_) != 0;
  }
  void CancelClose() override { glfwSetWindowShouldClose(window_, GLFW_FALSE); }
  std::vector<KeyPress> TakeKeyPresses() override { return std::exchange(presses_, {}); }
  std::vector<std::string> TakeDroppedPaths() override { return std::exchange(dropped_, {}); }
  void SetTitle(const std::string& title) override { glfwSetWindowTitle(window_, title.c_str()); }
  void SetMinimumSize(int width, int height) override {
    glfwSetWindowSizeLimits(window_, width, height, GLFW_DONT_CARE, GLFW_DONT_CARE);
  }
  void* native_window() const override { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
  std::vector<KeyPress> presses_;
  std::vector<std::string> dropped_;
};

template <typename T>
std::unique_ptr<RenderContext> TryCreate(const ContextOptions& options, std::string* why) {
  auto context = std::make_unique<T>();
  if (!context->Init(options, why)) return nullptr;
  return context;
}

}  // namespace

const char* ToString(ContextKind kind) {
  switch (kind) {
    case ContextKind::kAuto: return "auto";
    case ContextKind::kGlfw: return "glfw";
    case ContextKind::kOsmesa: return "osmesa";
    case ContextKind::kEgl: return "egl";
  }
  return "?";
}

bool ContextKindFromString(const std::string& name, ContextKind* kind) {
  for (ContextKind k :
       {ContextKind::kAuto, ContextKind::kGlfw, ContextKind::kOsmesa, ContextKind::kEgl}) {
    if (name == ToString(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

std::vector<std::string> ContextNames() { return {"auto", "glfw", "osmesa", "egl"}; }

bool ContextOptions::IsValid(std::string* why) const {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    if (why) *why = "size: " + std::to_string(width) + "x" + std::to_string(height) +
                    " is not in 1x1 .. 16384x16384";
    return false;
  }
  return true;
}

Image RenderContext::Capture() {
  MakeCurrent();
  const int w = width(), h = height();
  Image image(w, h, 4);
  GLint draw_binding = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_binding);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(draw_binding));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> bottom_up(static_cast<size_t>(w) * h * 4);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  const size_t row = static_cast<size_t>(w) * 4;
  for (int y = 0; y < h; ++y) {
    std::memcpy(image.pixels.data() + y * row, bottom_up.data() + (h - 1 - y) * row, row);
  }
  return image;
}

std::string RenderContext::RendererString() {
  MakeCurrent();
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + " | " + (version ? version : "?");
}

std::unique_ptr<RenderContext> CreateRenderContext(const std::string& name,
                                                   const ContextOptions& options,
                                                   std::string* why) {
  ContextKind kind = ContextKind::kAuto;
  if (!ContextKindFromString(name, &kind)) {
    if (why) *why = "unknown render context '" + name + "': valid names are " + JoinedNames();
    return nullptr;
  }
  if (!options.IsValid(why)) return nullptr;
  switch (kind) {
    case ContextKind::kGlfw: return TryCreate<GlfwContext>(options, why);
    case ContextKind::kOsmesa: return TryCreate<OsmesaContext>(options, why);
    case ContextKind::kEgl: return TryCreate<EglContext>(options, why);
    case ContextKind::kAuto: break;
  }
  std::string reasons;
  const char* display = std::getenv("DISPLAY");
  if (display != nullptr && display[0] != '\0') {
    std::string reason;
    if (auto context = TryCreate<GlfwContext>(options, &reason)) return context;
    reasons += reason + "; ";
  }
  std::string reason;
  if (auto context = TryCreate<EglContext>(options, &reason)) return context;
  reasons += reason + "; ";
  if (auto context = TryCreate<OsmesaContext>(options, &reason)) return context;
  reasons += reason;
  if (why) *why = "auto: no render context could be created: " + reasons;
  return nullptr;
}

}  // namespace viewaware::viz
