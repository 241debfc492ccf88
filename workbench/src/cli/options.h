// What the subcommands share, so that a flag means the same in every command and every
// command reads an annotation the same way:
//   --category NAME|SPEC   the category (else category.json beside the annotation)
//   --focal F              a focal length prior, pixels (weak: the annotation can move f)
//   --hold-focal           hold f at --focal F instead (focal_source "fixed")
//   --distortion K1,K2,P1,P2,K3   the lens's distortion (OpenCV's model and order, principal
//                          point at the image centre): the annotation is undistorted first
//   --no-cache, --cache-dir DIR   the compose fit cache (compose, evaluate-compose)
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/distortion.h"

#include "viewaware/calibration.h"
#include "viewaware/category.h"
#include "viewaware/compose.h"
#include "viewaware/image.h"
#include "viewaware/labelme.h"
#include "viewaware/scene.h"

namespace viewaware::cli {

void AddCategoryOption(CLI::App* command, std::string* category);

struct FocalArgs {
  double focal = 0.0;  // 0: not given
  bool hold = false;
  std::array<double, 5> distortion{};  // k1 k2 p1 p2 k3; zero: not given
};
// --focal (finite, > 0), --hold-focal and --distortion; --hold-focal without --focal is a
// usage error, and so is a --distortion that is not five finite numbers.
void AddFocalOptions(CLI::App* command, FocalArgs* args);

// A CLI11 check of a finite number that `accept` takes: otherwise "expected EXPECTED, got
// TEXT" (CLI11 prefixes the option's name). `name` is the value's placeholder in --help.
CLI::Validator FiniteNumberCheck(bool (*accept)(double), const std::string& expected,
                                 const std::string& name);
// focal_prior, hold_focal and distortion of the calibration from the flags.
void ApplyFocal(const FocalArgs& args, CalibrationOptions* options);

// An annotation read as every command reads it: the file's own checks (ReadLabelMe), then
// its category (when `need_category`, or when one is given or found beside the file), then
// its image (the real size against imageWidth / imageHeight), then its polygons: the image
// object when there is a category, else every polygon checked alike (ReadAnnotationPolygons).
// The object is built with `scene` (by default the geometry only: then only the image's size
// is read, and `image` has no pixels).
struct Annotation {
  LabelMeDocument document;
  std::optional<CategorySpec> spec;
  Image image;  // the object's image when there is one (moved there), else this one
  CoordinateFrame frame;
  std::optional<ImageObject> object;  // when spec
  std::vector<Polygon2d> polygons;    // when no spec
  std::vector<std::string> warnings;
};
Annotation ReadAnnotation(const std::string& file, const std::string& category,
                          bool need_category,
                          const SceneOptions& scene = SceneOptions::GeometryOnly());
// The annotation's image size: the object's image's when there is one, else `image`'s.
inline const Image& AnnotationImage(const Annotation& annotation) {
  return annotation.object ? annotation.object->image : annotation.image;
}

// The on-disk fit cache of the commands that compose (ComposeOptions::cache_dir): --no-cache
// reads and writes none; --cache-dir DIR chooses its folder.
struct ComposeCacheArgs {
  std::string dir;
  bool none = false;
};
void AddComposeCacheOptions(CLI::App* command, ComposeCacheArgs* args);
// The folder the flags name: "" with --no-cache, else --cache-dir, else
// DefaultComposeCacheDir() ($VIEWAWARE_COMPOSE_CACHE, ...).
std::string ComposeCacheDir(const ComposeCacheArgs& args);
// "fit cache DIR: N read, M written" on stderr (nothing without a cache).
void ReportComposeCache(const std::string& dir, int read, int written);

// --warp moments|least-squares (ComposeOptions::warp; CLI11 rejects any other name).
void AddWarpOption(CLI::App* command, WarpModel* warp);

// --weights "c=1,s=0.5,t=0.1,l=1" (any subset) into *weights; "" leaves them. False after
// "error: --weights: REASON" on stderr (ParseConjoinWeights's reason).
bool ApplyWeightsArg(const std::string& text, ConjoinWeights* weights);

}  // namespace viewaware::cli
