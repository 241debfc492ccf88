// Private: the one place GL declarations come from (glad2's generated loader), and small
// helpers shared by the GL translation units of viz.
#pragma once

#include <glad/gl.h>

#include <string>

namespace viewaware::viz::internal {

// Loads the GL functions through `load` unless `owner` was the last context loaded.
// Returns false when the loader found no GL 3.3 entry points.
bool LoadGlFor(const void* owner, GLADloadfunc load);
// Forgets `owner` (call when its context is destroyed) so a new context at the same address
// reloads.
void ForgetGlOwner(const void* owner);

// Compiles and links a vertex + fragment program; aborts with the info log on failure (the
// shaders are ours: a failure is a programmer error).
GLuint BuildProgram(const char* vertex_source, const char* fragment_source);

// A framebuffer object with an RGBA8 colour texture and a 24/8 depth-stencil renderbuffer.
struct FramebufferTarget {
  GLuint framebuffer = 0;
  GLuint color_texture = 0;
  GLuint depth_stencil = 0;
  int width = 0;
  int height = 0;

  void Resize(int new_width, int new_height);  // (re)allocates when the size changes
  void Release();
};

}  // namespace viewaware::viz::internal
