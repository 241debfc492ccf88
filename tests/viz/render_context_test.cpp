#include "viewaware/viz/render_context.h"

#include <doctest/doctest.h>

#include <cstdlib>

namespace viewaware::viz {
namespace {

TEST_CASE("an unknown context name is an error that lists the valid ones") {
  std::string why;
  auto context = CreateRenderContext("vulkan", ContextOptions{}, &why);
  CHECK(context == nullptr);
  CHECK(why == "unknown render context 'vulkan': valid names are auto, glfw, osmesa, egl");
}

TEST_CASE("context kinds round-trip through their names") {
  for (const std::string& name : ContextNames()) {
    ContextKind kind;
    REQUIRE(ContextKindFromString(name, &kind));
    CHECK(name == ToString(kind));
  }
  ContextKind kind;
  CHECK_FALSE(ContextKindFromString("OSMesa", &kind));
}

TEST_CASE("the default context options are valid, a zero size is not") {
  std::string why;
  CHECK(ContextOptions{}.IsValid(&why));
  ContextOptions options;
  options.width = 0;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "size: 0x800 is not in 1x1 .. 16384x16384");
  CHECK(CreateRenderContext("osmesa", options, &why) == nullptr);
}

TEST_CASE("an osmesa context reports llvmpipe and captures its clear colour") {
  setenv("LP_NUM_THREADS", "2", 1);
  std::string why;
  ContextOptions options;
  options.width = 8;
  options.height = 4;
  auto context = CreateRenderContext("osmesa", options, &why);
  REQUIRE_MESSAGE(context != nullptr, why);
  CHECK(context->kind() == ContextKind::kOsmesa);
  CHECK(context->offscreen());
  CHECK(context->RendererString().find("llvmpipe") != std::string::npos);
  const float clear[4] = {1.0f, 0.0f, 0.0f, 1.0f};
  context->BeginFrame(clear);
  context->EndFrame();
  const Image pixels = context->Capture();
  REQUIRE(pixels.width == 8);
  REQUIRE(pixels.height == 4);
  REQUIRE(pixels.channels == 4);
  CHECK(pixels.at(7, 3)[0] == 255);
  CHECK(pixels.at(7, 3)[1] == 0);
}

}  // namespace
}  // namespace viewaware::viz

namespace viewaware::viz {
namespace {

TEST_CASE("auto picks an offscreen context when DISPLAY is unset") {
  setenv("LP_NUM_THREADS", "2", 1);
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  unsetenv("DISPLAY");
  std::string why;
  ContextOptions options;
  options.width = 4;
  options.height = 4;
  auto context = CreateRenderContext("auto", options, &why);
  if (!saved.empty()) setenv("DISPLAY", saved.c_str(), 1);
  REQUIRE_MESSAGE(context != nullptr, why);
  CHECK(context->offscreen());
  CHECK((context->kind() == ContextKind::kEgl || context->kind() == ContextKind::kOsmesa));
}

TEST_CASE("a glfw window clears and captures (needs DISPLAY, e.g. under Xvfb)") {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || display[0] == '\0') {
    MESSAGE("skipped: DISPLAY is not set");
    return;
  }
  std::string why;
  ContextOptions options;
  options.width = 32;
  options.height = 16;
  options.visible = false;
  auto context = CreateRenderContext("glfw", options, &why);
  REQUIRE_MESSAGE(context != nullptr, why);
  CHECK_FALSE(context->offscreen());
  const float clear[4] = {0.0f, 1.0f, 0.0f, 1.0f};
  context->BeginFrame(clear);
  const Image pixels = context->Capture();  // before EndFrame: the back buffer
  context->EndFrame();
  REQUIRE(pixels.width == 32);
  CHECK(pixels.at(5, 5)[1] == 255);
  CHECK(pixels.at(5, 5)[0] == 0);
}

}  // namespace
}  // namespace viewaware::viz
