// consumer ANNOTATION.json: loads the annotation (its category.json beside it), calibrates
// the coordinate frame, fits the structure-aware cuboids and prints, one per line:
//   focal F           the calibrated focal length (px), %.3f
//   cuboids N         the fitted proxies
//   viz R G B A       the centre pixel of a 64x48 offscreen frame cleared to (51, 102, 153)
// Exit 0 on success, 1 when a step fails, 2 on bad input.
#include <cstdio>
#include <string>
#include <vector>

#include "viewaware/calibration.h"
#include "viewaware/errors.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"
#include "viewaware/viz/render_context.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer ANNOTATION.json\n");
    return 2;
  }
  const std::string file = argv[1];
  try {
    const viewaware::CategorySpec spec = viewaware::ResolveCategory(file, "");
    std::vector<std::string> warnings;
    viewaware::ImageObject object =
        viewaware::LoadImageObject(file, spec, viewaware::SceneOptions(), &warnings);
    viewaware::CalibrationOptions calibration;
    viewaware::CalibrationSummary calibrated;
    if (!viewaware::Calibrate(calibration, viewaware::CalibrationInputOf(object), &calibrated)) return 1;
    object.camera = calibrated.camera;
    std::printf("focal %.3f\n", calibrated.camera.focal);

    viewaware::ProxyFitOptions fit;
    fit.spec = &spec;
    viewaware::ProxyFitSummary summary;
    if (!viewaware::FitProxies(fit, calibrated.camera, &object, &summary)) return 1;
    std::printf("cuboids %zu\n", object.components.size());
  } catch (const viewaware::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }

  viewaware::viz::ContextOptions options;
  options.width = 64;
  options.height = 48;
  std::string why;
  auto context = viewaware::viz::CreateRenderContext("osmesa", options, &why);
  if (!context) {
    std::fprintf(stderr, "viz: %s\n", why.c_str());
    return 1;
  }
  const float clear[4] = {0.2f, 0.4f, 0.6f, 1.0f};
  context->BeginFrame(clear);
  context->EndFrame();
  const viewaware::Image frame = context->Capture();
  const std::uint8_t* p = frame.at(32, 24);
  std::printf("viz %d %d %d %d\n", p[0], p[1], p[2], p[3]);
  return 0;
}
