#include "cli/options.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "viewaware/compose.h"

namespace viewaware::cli {

void AddCategoryOption(CLI::App* command, std::string* category) {
  command->add_option("--category", *category,
                      "category name or spec file (default: category.json beside the file)");
}

CLI::Validator FiniteNumberCheck(bool (*accept)(double), const std::string& expected,
                                 const std::string& name) {
  return CLI::Validator(
      [accept, expected](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || !accept(value)) {
          return "expected " + expected + ", got " + text;
        }
        return "";
      },
      name);
}

void AddFocalOptions(CLI::App* command, FocalArgs* args) {
  const CLI::Validator finite_positive = FiniteNumberCheck(
      [](double value) { return value > 0.0; }, "a finite focal length > 0 in pixels", "PIXELS");
  CLI::Option* focal = command->add_option(
      "--focal", args->focal,
      "focal length prior in pixels (weak; default 1.2 * max(width, height))");
  focal->check(finite_positive);
  command->add_flag("--hold-focal", args->hold, "hold f at --focal F (focal_source fixed)")
      ->needs(focal);
  AddDistortionOption(command, &args->distortion,
                      "the annotation is undistorted before calibrating");
}

void ApplyFocal(const FocalArgs& args, CalibrationOptions* options) {
  options->focal_prior = args.focal;
  options->hold_focal = args.hold && args.focal > 0.0;
  options->distortion = args.distortion;
}

Annotation ReadAnnotation(const std::string& file, const std::string& category,
                          bool need_category, const SceneOptions& scene) {
  Annotation annotation;
  annotation.document = ReadLabelMe(file);
  std::error_code ec;
  const bool beside = std::filesystem::is_regular_file(
      std::filesystem::path(file).parent_path() / "category.json", ec);
  if (need_category || !category.empty() || beside) {
    annotation.spec = ResolveCategory(file, category);
  }
  Image image = LoadLabelMeImage(annotation.document, annotation.spec && scene.NeedsPixels());
  if (annotation.spec) {
    annotation.object = BuildImageObject(annotation.document, std::move(image), *annotation.spec,
                                         scene, &annotation.warnings);
    annotation.frame = annotation.object->frame;
  } else {
    annotation.image = std::move(image);
    annotation.frame = ExtractCoordinateFrame(annotation.document);
    annotation.polygons = ReadAnnotationPolygons(annotation.document, annotation.image, scene,
                                                 &annotation.warnings);
  }
  return annotation;
}

void AddComposeCacheOptions(CLI::App* command, ComposeCacheArgs* args) {
  command->add_flag("--no-cache", args->none,
                    "calibrate and fit every source anew; read and write no fit cache");
  command->add_option("--cache-dir", args->dir,
                      "the fit cache's folder (default $VIEWAWARE_COMPOSE_CACHE, else "
                      "~/.cache/viewaware/compose)");
}

void AddWarpOption(CLI::App* command, WarpModel* warp) {
  std::vector<std::string> names;
  for (WarpModel model : {WarpModel::kMoments, WarpModel::kLeastSquares}) names.push_back(WarpModelName(model));
  command
      ->add_option_function<std::string>(
          "--warp", [warp](const std::string& name) { ParseWarpModel(name, warp); },
          "how A_i is fitted: moments (the proxy outlines' area moments, default) or "
          "least-squares (the paper's fit to the reference points)")
      ->check(CLI::IsMember(names));
}

bool ApplyWeightsArg(const std::string& text, ConjoinWeights* weights) {
  std::string why;
  if (text.empty() || ParseConjoinWeights(text, weights, &why)) return true;
  std::fprintf(stderr, "error: --weights: %s\n", why.c_str());
  return false;
}

std::string ComposeCacheDir(const ComposeCacheArgs& args) {
  if (args.none) return "";
  return args.dir.empty() ? DefaultComposeCacheDir() : args.dir;
}

void ReportComposeCache(const std::string& dir, int read, int written) {
  if (dir.empty()) return;
  std::fprintf(stderr, "fit cache %s: %d read, %d written\n", dir.c_str(), read, written);
}

}  // namespace viewaware::cli
