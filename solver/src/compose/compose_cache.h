// Private: the on-disk fit cache of the compose stage (compose.h, ComposeOptions::cache_dir).
//
// One file per annotation and result kind, named by its key: <cache_dir>/<key>.fit.json (the
// calibrated camera, the proxies, the major colours and the texture pixels (inpainted where
// occluded) of a source) and <cache_dir>/<key>.theme.json (its colour theme). The key is a 128-bit hash of
// everything the result depends on: the annotation's bytes, its image's bytes, the category
// spec, the options that reach the computation, and the build (the GNU build ids of every
// loaded binary: any rebuild of the program or of a library it loads starts a new cache).
// So an entry is never stale: an edited annotation, image, option or program has another
// key; old entries are simply not read again (delete the folder to reclaim them).
// Entries are written atomically (WriteFileAtomically); one that cannot be parsed, is of
// another format, names another key or does not match the annotation it is read for
// (component names, pixel counts) is ignored and rewritten, never trusted and never fatal.
// Add a field to the key functions when you add an option that changes the result.
#pragma once

#include <optional>
#include <string>

#include "viewaware/color.h"
#include "viewaware/compose.h"
#include "viewaware/labelme.h"

namespace viewaware::internal {

// The bytes a source's results depend on, read once: the annotation and its image file (or
// nothing more when the image is embedded in the annotation as imageData).
struct AnnotationBytes {
  std::string annotation;
  std::string image;
  LabelMeDocument document;  // parsed from `annotation`
};
// Throws InputError as ReadLabelMe / ReadFileToString do.
AnnotationBytes ReadAnnotationBytes(const std::string& path);

std::string FitCacheKey(const AnnotationBytes& bytes, const CategorySpec& spec,
                        const ComposeOptions& options);
std::string ThemeCacheKey(const AnnotationBytes& bytes, const CategorySpec& spec,
                          const ComposeOptions& options);

// What a fit entry restores into a source whose object was built without textures and
// without its major colours (CachedFitObject).
struct CachedFit {
  Camera camera;
  std::vector<Cuboid> proxies;  // per component, in component order
  std::vector<ProxyShape> shapes;  // the solid each proxy bounds
  std::vector<std::array<Eigen::Vector3d, 2>> major_colors;  // rgb, lab
  std::vector<double> major_color_shares;
  // Per component: RGB of every pixel of its mask; empty for an entry without textures
  // (written by `train`, which needs none: compositing computes them and rewrites the entry).
  std::vector<std::string> textures;
};

// The annotation's object as an entry is checked against and restored into: its masks and
// contact graph rebuilt (cheap), no textures, major colours from two samples (the entry's
// replace them); without `scene.build_colors`, none, and the image's pixels are not read.
ImageObject CachedFitObject(const AnnotationBytes& bytes, const CategorySpec& spec,
                            const SceneOptions& scene);
// The entry for `key` in `dir` checked against `object` (image size, components by name
// and, with textures, their mask pixel counts); nullopt when absent, unreadable or not
// matching.
std::optional<CachedFit> ReadFitCache(const std::string& dir, const std::string& key,
                                      const ImageObject& object);
// Writes the fitted `source` under `key`, with its textures when every component has one,
// else without. False (nothing written) when the folder or file cannot be written; never
// throws.
bool WriteFitCache(const std::string& dir, const std::string& key, const ComposeSource& source);
// Fills camera, proxies and major colours of `object` (a CachedFitObject) from `fit`, and
// with `textures` its textures: the entry's, or computed (ComponentTexture with `scene`)
// when it has none.
void RestoreFit(const CachedFit& fit, bool textures, const SceneOptions& scene, ImageObject* object);

std::optional<ColorSet> ReadThemeCache(const std::string& dir, const std::string& key);
bool WriteThemeCache(const std::string& dir, const std::string& key, const ColorSet& theme);

}  // namespace viewaware::internal
