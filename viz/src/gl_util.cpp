#include <cstdio>
#include <cstdlib>
#include <vector>

#include "gl.h"

namespace viewaware::viz::internal {

namespace {
const void* g_loaded_owner = nullptr;
}  // namespace

bool LoadGlFor(const void* owner, GLADloadfunc load) {
  if (owner == g_loaded_owner && owner != nullptr) return true;
  const int version = gladLoadGL(load);
  if (version == 0) {
    g_loaded_owner = nullptr;
    return false;
  }
  g_loaded_owner = owner;
  return true;
}

void ForgetGlOwner(const void* owner) {
  if (g_loaded_owner == owner) g_loaded_owner = nullptr;
}

namespace {

GLuint CompileShader(GLenum stage, const char* source) {
  const GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(shader, sizeof(log), nullptr, log);
    std::fprintf(stderr, "viz: shader does not compile: %s\n%s\n", log, source);
    std::abort();
  }
  return shader;
}

}  // namespace

GLuint BuildProgram(const char* vertex_source, const char* fragment_source) {
  const GLuint vertex = CompileShader(GL_VERTEX_SHADER, vertex_source);
  const GLuint fragment = CompileShader(GL_FRAGMENT_SHADER, fragment_source);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  glLinkProgram(program);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(program, sizeof(log), nullptr, log);
    std::fprintf(stderr, "viz: program does not link: %s\n", log);
    std::abort();
  }
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  return program;
}

void FramebufferTarget::Resize(int new_width, int new_height) {
  if (framebuffer != 0 && new_width == width && new_height == height) return;
  Release();
  width = new_width;
  height = new_height;
  GLint previous = 0;
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous);
  glGenTextures(1, &color_texture);
  glBindTexture(GL_TEXTURE_2D, color_texture);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glGenRenderbuffers(1, &depth_stencil);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_stencil);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, width, height);
  glGenFramebuffers(1, &framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_texture, 0);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                            depth_stencil);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    std::fprintf(stderr, "viz: framebuffer %dx%d is incomplete\n", width, height);
    std::abort();
  }
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
}

void FramebufferTarget::Release() {
  if (framebuffer != 0) glDeleteFramebuffers(1, &framebuffer);
  if (color_texture != 0) glDeleteTextures(1, &color_texture);
  if (depth_stencil != 0) glDeleteRenderbuffers(1, &depth_stencil);
  framebuffer = color_texture = depth_stencil = 0;
  width = height = 0;
}

}  // namespace viewaware::viz::internal
