#include "cli/options.h"

#include <cmath>
#include <filesystem>

namespace viewaware::cli {
namespace {
constexpr const char* kDistortionNames[5] = {"k1", "k2", "p1", "p2", "k3"};
}  // namespace

void AddCategoryOption(CLI::App* command, std::string* category) {
  command->add_option("--category", *category,
                      "category name or spec file (default: category.json beside the file)");
}

void AddFocalOptions(CLI::App* command, FocalArgs* args) {
  const CLI::Validator finite_positive(
      [](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !std::isfinite(value) || !(value > 0.0)) {
          return "expected a finite focal length > 0 in pixels, got " + text;
        }
        return "";
      },
      "PIXELS");
  CLI::Option* focal = command->add_option(
      "--focal", args->focal,
      "focal length prior in pixels (weak; default 1.2 * max(width, height))");
  focal->check(finite_positive);
  command->add_flag("--hold-focal", args->hold, "hold f at --focal F (focal_source fixed)")
      ->needs(focal);
  command
      ->add_option_function<std::string>(
          "--distortion",
          [args](const std::string& text) {
            std::string why;
            if (!ParseDistortion(text, &args->distortion, &why)) throw CLI::ValidationError("--distortion", why);
          },
          "the lens's distortion k1,k2,p1,p2,k3 (OpenCV's model and order, principal point at "
          "the image centre): the annotation is undistorted before calibrating")
      ->type_name("K1,K2,P1,P2,K3");
}

bool ParseDistortion(const std::string& text, std::array<double, 5>* coefficients,
                     std::string* why) {
  std::array<double, 5> parsed{};
  size_t start = 0;
  int count = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (count == 5) {
      *why = "expected 5 comma-separated coefficients k1,k2,p1,p2,k3, got more: " + text;
      return false;
    }
    double value = 0.0;
    if (item.empty() || !CLI::detail::lexical_cast(item, value) || !std::isfinite(value)) {
      *why = "coefficient " + std::to_string(count + 1) + " (" + kDistortionNames[count] +
             ") is not a finite number: '" + item + "'";
      return false;
    }
    parsed[count++] = value;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (count != 5) {
    *why = "expected 5 comma-separated coefficients k1,k2,p1,p2,k3, got " + std::to_string(count) +
           ": " + text;
    return false;
  }
  *coefficients = parsed;
  return true;
}

void ApplyFocal(const FocalArgs& args, CalibrationOptions* options) {
  options->focal_prior = args.focal;
  options->hold_focal = args.hold && args.focal > 0.0;
  options->distortion = args.distortion;
}

Annotation ReadAnnotation(const std::string& file, const std::string& category,
                          bool need_category) {
  Annotation annotation;
  annotation.document = ReadLabelMe(file);
  std::error_code ec;
  const bool beside = std::filesystem::is_regular_file(
      std::filesystem::path(file).parent_path() / "category.json", ec);
  if (need_category || !category.empty() || beside) {
    annotation.spec = ResolveCategory(file, category);
  }
  annotation.image = LoadLabelMeImage(annotation.document);
  if (annotation.spec) {
    annotation.object = BuildImageObject(annotation.document, annotation.image, *annotation.spec,
                                         SceneOptions(), &annotation.warnings);
    annotation.frame = annotation.object->frame;
  } else {
    annotation.frame = ExtractCoordinateFrame(annotation.document);
    annotation.polygons = ReadAnnotationPolygons(annotation.document, annotation.image,
                                                 SceneOptions(), &annotation.warnings);
  }
  return annotation;
}

}  // namespace viewaware::cli
