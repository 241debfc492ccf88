// Proxy-guided component compositing (§3.3, Figs. 2, 3, 6): puts components of image objects
// photographed from different viewpoints together into one image object seen from the base
// image's viewpoint. Per source image: calibration + structure-aware cuboids (cached per
// annotation); slots with 3D contact points; the 3D conjoin  wc*Ec + ws*Es + wt*Et  over a
// per-proxy scale s_i and translation t_i (Ceres, stage "conjoin"); per component an affine
// warp A_i taking its proxy as its own camera sees it onto the transformed proxy as the base
// camera sees it (WarpModel; the paper's least-squares fit to 200 boundary reference points
// lifted onto the proxy is one choice); the BFS 2D conjoin from the base type; layering by
// depth with feathered seams. `direct` is the Fig. 2(b) baseline (bounding boxes, no 3D).
//
// Frames and units. Every image's world frame is the object frame of its own annotation
// (origin on the footprint, z up, x = 0 the reflection plane) and its unit is its own up
// point (world (0, 0, 1)). Parts are brought into the base frame by the identity: the
// annotation convention makes the frames of two images of one category correspond, up to
// each annotator's choice of unit; that residual scale mismatch is exactly what the
// conjoin's s_i absorbs (Ec's size terms pull connected proxies to compatible sizes).
//
// Every intermediate stays in the Composition (slots, contact points, reference points and
// targets, s_i / t_i, A_i, BFS order and translations, layers) so that a workbench stage
// can draw it; the steps can be run one by one (PrepareComposition, ConjoinProxies,
// WarpComponents, Conjoin2d, Layer) to re-solve with other weights.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "viewaware/calibration.h"
#include "viewaware/camera.h"
#include "viewaware/color.h"
#include "viewaware/image.h"
#include "viewaware/observer.h"
#include "viewaware/proxies.h"
#include "viewaware/scene.h"

namespace viewaware {

// ---- The compose spec ---------------------------------------------------------------------
// {"category": "chair", "base": "chair_03.json",
//  "parts": [{"component": "back#1", "from": "chair_17.json"},
//            {"component": "front_leg", "from": "chair_09.json"}]}
// Paths relative to the spec's folder. "type" without "#instance" takes every instance of
// the type from the source and replaces every instance of it in the base. Unknown fields are
// kept (extra) and written back by ComposeSpecToJson. "without": ["arm", ...] (in extra)
// leaves those types out of the composite, the base's own instances included.
struct ComposePart {
  std::string component;  // "type" or "type#instance"
  std::string from;       // as written in the spec
  std::string from_path;  // resolved against the spec's folder
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

struct ComposeSpec {
  std::string path;  // the spec file (names it in errors)
  std::string category;
  std::string base, base_path;
  std::vector<ComposePart> parts;
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

// Throws InputError(path, field, reason) for a malformed spec (missing or mistyped field,
// an empty component name). Files are checked later, by PrepareComposition.
ComposeSpec ParseComposeSpec(const std::string& json_text, const std::string& path);
ComposeSpec ReadComposeSpec(const std::string& path);
std::string ComposeSpecToJson(const ComposeSpec& spec);

// ---- Options -------------------------------------------------------------------------------
struct ConjoinWeights {
  double contact = 1.0;      // wc, per world unit^2
  double scale = 0.5;        // ws, per (unitless) scale^2
  double translation = 0.1;  // wt, per world unit^2
  // wl: a factor on wc for Ec's two size terms alone (|s_i l_i - s_j ll_j|^2 and its mirror);
  // the paper weights them as the contact points, wl = 1. 0 leaves each imported part its own
  // size, as the demo's true composites do: the size terms are what keeps the view-aware
  // composites from them when the parts' sizes disagree (README, Compositing).
  double size = 1.0;
};
// "c=1,s=0.5,t=0.1,l=1" (any subset). False with a reason for an unknown name, a non-number
// or a negative weight.
bool ParseConjoinWeights(const std::string& text, ConjoinWeights* weights, std::string* why);

// How A_i is fitted (compose_warp.cpp).
// - kMoments (the default): the proxy's projected outline (the convex hull of its corners)
//   in the source camera onto the transformed proxy's outline in the base camera, matched by
//   their area moments (centroid and second moments); the orthogonal part (a rotation, or a
//   reflection when the view turns a part's other side towards the base camera) keeps an
//   upright part's vertical axis vertical (a proxy at least half as tall as its narrower side,
//   or a cylinder_z or ellipsoid of round cross-section however flat: ComposedComponent::shape),
//   else follows the corners' correspondence (FitMomentAffine).
// - kLeastSquares: the paper's least-squares affine on the reference points and the proxy's
//   corners (FitAffine with corner_weight and similarity_spread_px). Where the view turns a
//   part about its long axis (a leg or a pole from 60 degrees away), point correspondences
//   regress its width towards zero (regression dilution: a point on the near edge maps into
//   the middle of the new outline), so thin parts come out thin or vanish; measured on the
//   demo's compose cases in the README.
enum class WarpModel { kMoments, kLeastSquares };
const char* WarpModelName(WarpModel model);  // "moments", "least-squares"
bool ParseWarpModel(const std::string& name, WarpModel* model);

struct ComposeOptions {
  ConjoinWeights weights;
  WarpModel warp = WarpModel::kMoments;
  bool direct = false;             // the Fig. 2(b) baseline: no 3D reasoning
  int reference_points = 200;      // n_i: boundary samples per component
  double corner_weight = 1.0;      // the proxy's 8 corners in the A_i fit, their total weight
                                   // relative to the boundary points' (compose_warp.cpp); 0 = none
  double similarity_spread_px = 10.0;  // A_i regularised towards a similarity below this
                                      // spread of the points (FitAffine); 0 = plain
  int bfs_iterations = 20;         // push-onto-boundary rounds per BFS step
  double feather_px = 3.0;         // seam feathering width (pixels); 0 = hard edges
  int max_iterations = 100;        // conjoin LM iterations
  // Hold the base image's own components (s = 1, t = 0) in the conjoin: the imported parts
  // move to meet them. The paper moves every proxy; with the base held the base photo's
  // parts stay exactly where it shows them (and the BFS root is not warped). false: Eq. 2
  // over every proxy.
  bool hold_base = true;
  bool color = true;               // colour optimisation (color.h), before layering
  ColorOptions color_options;
  // The on-disk fit cache (compose_cache.h): a folder for one file per annotation with its
  // calibrated camera, proxies, major colours, inpainted texture pixels and colour theme,
  // keyed by a hash of the annotation's and its image's bytes, the category, these options
  // and the build. "" (the default): none, every source is calibrated and fitted anew.
  // `viewaware compose` uses DefaultComposeCacheDir() unless --no-cache.
  std::string cache_dir;
  SceneOptions scene;              // for loading the annotations
  // Per source (source, spec set per file); their observers see every source's calibration
  // (its observed, final solve) and cuboid fit that is computed, not read from a cache.
  CalibrationOptions calibration;
  ProxyFitOptions fit;
  std::vector<SolverObserver*> observers;  // of the conjoin solve (stage "conjoin")
  // Cancel (the workbench's button, compose's Ctrl-C; may be null): read before each
  // source is prepared and at every iteration of its calibration and cuboid fit, which it
  // stops. Once set, preparing a source throws ComposeCancelled: nothing of the source is kept
  // (in the SourceCache or the fit cache). Not read by the steps after the preparation (the
  // conjoin stops through `observers`).
  const std::atomic<bool>* cancel = nullptr;

  bool IsValid(std::string* why) const;
};

// Thrown when ComposeOptions::cancel stops the preparation of a source: "SPEC: cancelled while
// preparing SOURCE".
class ComposeCancelled : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---- Colour data ---------------------------------------------------------------------------
// The preprocessing stage of the colour optimisation: a theme per image of a dataset and the
// palette of all themes. The dataset of a composition is the folder of its base annotation
// (every LabelMe annotation of the category in it).
struct ColorDataset {
  std::string folder;
  std::vector<ColorSet> themes;  // ColorSet::source = the annotation
  ColorSet palette;
};

// ---- Sources -------------------------------------------------------------------------------
// One annotation, calibrated and fitted (Component::proxy filled, camera set).
struct ComposeSource {
  std::string path;
  ImageObject object;
  CalibrationSummary calibration;
  ProxyFitSummary fit;
  // Restored from the on-disk fit cache: `calibration` holds only the camera and `fit` is
  // empty (NOT_RUN); the object's camera, proxies, major colours and textures are the ones
  // the original run computed.
  bool from_disk_cache = false;
};

// Per-annotation cache of calibrated + fitted sources within a run (or a workbench session):
// a dataset is fitted once, whatever the number of compose cases using it.
class SourceCache {
 public:
  // Loads, calibrates and fits `path`. Throws InputError(spec_path, field, reason) when the
  // file is missing, of another category, or fails to calibrate / fit; ComposeCancelled when
  // options.cancel is set before or while it is prepared.
  std::shared_ptr<const ComposeSource> Get(const std::string& path, const CategorySpec& spec,
                                           const ComposeOptions& options,
                                           const std::string& spec_path,
                                           const std::string& field);
  int size() const { return static_cast<int>(sources_.size()); }
  // Of the sources and themes computed by this cache: how many came from the on-disk cache
  // (ComposeOptions::cache_dir) and how many were computed and written to it.
  int disk_hits() const { return disk_hits_; }
  int disk_writes() const { return disk_writes_; }

  // The themes of every annotation in `folder` (a file that is no LabelMe annotation of
  // `spec` is skipped) and their palette; computed once per folder.
  std::shared_ptr<const ColorDataset> Colors(const std::string& folder, const CategorySpec& spec,
                                             const ComposeOptions& options);

 private:
  std::map<std::string, std::shared_ptr<const ComposeSource>> sources_;
  std::map<std::string, std::shared_ptr<const ColorDataset>> colors_;
  int disk_hits_ = 0, disk_writes_ = 0;
};

// The fit cache's folder by default: $VIEWAWARE_COMPOSE_CACHE, else
// $XDG_CACHE_HOME/viewaware/compose, else ~/.cache/viewaware/compose ("" without a home).
std::string DefaultComposeCacheDir();

// ---- The composition and its intermediates -------------------------------------------------
// A slot of a host component (§3.3): the type it connects to, one 3D contact point, the
// size of the proxy it connects to in its own source image (the paper's ll), and the 2D
// contact points of the contact edge (source image pixels).
//
// The 2D contact points the BFS matches (warped_contact_points_px) are, view-aware, the
// contact region's samples (its centre and its corners halfway to the centre) projected with
// the source camera, then A_i applied; with `direct` (no 3D) the contact edge's samples,
// A_i applied. The edge's samples are where the two silhouettes touch in the source image,
// which is view-dependent: a chair's back leg seen past the seat touches it along the seat's
// lower outline, 40 px below where its top (under the seat) projects, and a leg seen from
// another side touches it elsewhere again; matching the two sets' centres moved imported
// legs, arms, wings and handles 10-40 px off the places their conjoined proxies give them.
// The region's samples are of one 3D place in both images, so after the conjoin the BFS
// only corrects what the affine A_i does not reproduce of the proxies' change of view.
struct Slot {
  std::string partner_type;
  std::string partner_name;  // the partner in the source image, e.g. "front_leg#2"
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  // source = base frame, world units
  Cuboid contact_region;     // ContactRegion of the two proxies; contact_point is its centre
  Eigen::Vector3d partner_size = Eigen::Vector3d::Ones();
  std::vector<Eigen::Vector2d> contact_points_px;        // the contact edge's, source image
  std::vector<Eigen::Vector2d> warped_contact_points_px;  // what the BFS matches (above)
};

struct ComposedComponent {
  std::string name;           // "type#instance" in the composite
  std::string type;
  int source = 0;             // index into Composition::sources (0 = the base)
  int component = -1;         // index in that source's components
  Cuboid proxy;               // its source proxy, in the base frame
  ProxyShape shape = ProxyShape::kBox;  // the solid the proxy bounds (Component::proxy_shape)
  std::vector<Slot> slots;
  int block = -1;             // the conjoin parameter block (symmetric pairs share one)
  bool mirrored = false;      // uses its block's t mirrored in x = 0
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();         // s_i
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // t_i
  Cuboid conjoined;           // T_i applied to the proxy
  // Warp: reference points a_ir (source pixels), their 3D points, targets b_ir (base pixels).
  std::vector<Eigen::Vector2d> reference_points_px;
  std::vector<Eigen::Vector3d> reference_points_3d;
  std::vector<Eigen::Vector2d> target_points_px;
  Eigen::Matrix<double, 2, 3> affine = Eigen::Matrix<double, 2, 3>::Identity();  // A_i
  Eigen::Vector2d translation_px = Eigen::Vector2d::Zero();  // from the BFS
  int bfs_order = -1;          // 0 = the base component; -1 = not reached
  double depth = 0.0;          // of the conjoined proxy's centre in the base camera
  int label = 0;               // grey level in the labels image
  // Base-image sized: after WarpComponents the mask under A_i alone (what the BFS reads);
  // after Layer texture (RGB) and mask under A_i and the BFS translation (what is painted).
  Image warped_texture;
  Image warped_mask;           // 0 / 255
  // Source-image sized: its texture after the colour transfer (empty: the source's own).
  Image recolored_texture;
};

// The colour chosen for one component type (every instance takes it).
struct ColorChoice {
  std::string type;
  Eigen::Vector3d own_lab = Eigen::Vector3d::Zero();     // its major colour (the largest part's)
  Eigen::Vector3d chosen_lab = Eigen::Vector3d::Zero();
  int palette_index = -1;   // in the shifted palette; -1: kept (the base type sets the hue)
  double weight = 0.0;      // its share of the composite's pixels
  double gain = 0.0;        // objective with the chosen colour minus with its own (others chosen)
};

struct CompositionColor {
  bool applied = false;
  std::string model;                             // CompatibilityModel::Name()
  std::shared_ptr<const ColorDataset> dataset;   // themes and palette
  ColorSet shifted;                              // the palette with the base hue
  double base_hue_deg = 0.0;                     // L*a*b* hue of the base's major colour
  std::vector<ColorChoice> choices;
  double compatibility_before = 0.0, compatibility_after = 0.0;  // of the composite's theme
  double objective = 0.0;   // compatibility_after - fidelity penalty
  int rounds = 0;           // coordinate-ascent rounds used
};

// Matched slots: component a's slot slot_a meets component b's slot slot_b.
struct SlotPair {
  int a = -1, b = -1;
  int slot_a = -1, slot_b = -1;
};

struct BfsStep {
  int from = -1, to = -1;  // component `to` translated towards `from`
  int pair = -1;           // index into Composition::pairs
  Eigen::Vector2d translation_px = Eigen::Vector2d::Zero();
  int iterations = 0;      // push-onto-boundary rounds used
};

// Ec, Es, Et as the paper writes them (no factor 1/2), weights included.
struct ConjoinEnergies {
  double contact = 0.0, scale = 0.0, translation = 0.0;
  double total() const { return contact + scale + translation; }
};

struct Composition {
  std::string spec_path;
  CategorySpec category;
  std::vector<std::shared_ptr<const ComposeSource>> sources;  // [0] = the base
  Camera base_camera;
  std::vector<ComposedComponent> components;
  std::vector<SlotPair> pairs;
  std::vector<BfsStep> bfs;
  std::vector<int> paint_order;  // components, far to near
  ConjoinEnergies before, after;
  SolveSummary solve;            // of the conjoin (NOT_RUN for direct)
  Image composite;               // RGBA, base-image sized, transparent outside the object
  Image labels;                  // 1 channel, one grey level per component, 0 outside
  CompositionColor color;
  std::vector<std::string> warnings;
};

// Loads (through `cache`) the base and every source, assembles the components, and builds
// their slots and slot pairs. Throws InputError(spec.path, "parts[k].<field>", reason) for a
// component its source lacks, a source of another category, a missing file, a part with no
// slot to connect to, a source that fails to calibrate.
Composition PrepareComposition(const ComposeSpec& spec, const ComposeOptions& options,
                               SourceCache* cache);

// The 3D conjoin (Eq. 2). Fills scale, translation, conjoined, depth, before/after, solve.
// False when the solve is unusable.
bool ConjoinProxies(const ComposeOptions& options, Composition* composition);

// The energies at the components' current s_i, t_i.
ConjoinEnergies EvaluateConjoinEnergies(const ConjoinWeights& weights,
                                        const Composition& composition);

// Reference points, targets and A_i (or, with options.direct, the bounding-box similarity),
// warped textures, masks and slot contact points.
void WarpComponents(const ComposeOptions& options, Composition* composition);

// The BFS 2D conjoin from the base type: translation_px, bfs_order, bfs.
void Conjoin2d(const ComposeOptions& options, Composition* composition);

// Colour optimisation (color.h): chooses a colour per type from the dataset's palette shifted
// to the base type's hue, and fills recolored_texture and composition->color. Needs the
// warped masks (after WarpComponents).
void OptimizeColors(const ColorOptions& options, std::shared_ptr<const ColorDataset> dataset,
                    const CompatibilityModel& model, Composition* composition);

// Paint order (far to near: where two warped components overlap, the one whose conjoined
// proxy the base camera's rays meet first there is in front; otherwise, and with
// options.direct, by the depth of the proxies' centres), feathered composite and labels.
void Layer(const ComposeOptions& options, Composition* composition);

// All of the above (colour when options.color: the dataset through the cache, the model from
// options.color_options.model_path). Returns false when the conjoin was unusable (the composite is still made).
bool Compose(const ComposeSpec& spec, const ComposeOptions& options, SourceCache* cache,
             Composition* composition);

// Least-squares 2D affine map from `from` to `to`, each pair weighted (weights missing or
// shorter: 1) (at least 3 non-collinear points; else the translation between the centroids).
// similarity_spread_px > 0: regularised towards the least-squares similarity, so that along
// a direction in which `from` spreads less than that the map keeps the similarity's scale.
Eigen::Matrix<double, 2, 3> FitAffine(const std::vector<Eigen::Vector2d>& from,
                                      const std::vector<Eigen::Vector2d>& to,
                                      const std::vector<double>& weights = {},
                                      double similarity_spread_px = 0.0);

// The affine taking the convex hull of `from` onto the convex hull of `to` (the same points
// seen by two cameras, in the same order): L = C_to^(1/2) Q C_from^(-1/2) with C the hulls'
// area covariances and Q the orthogonal matrix (rotation or reflection) nearest the whitened
// cross-covariance of the points; the hulls' centroids matched. So the outline's extent along
// every direction is carried over exactly, whatever the correspondence of single points.
// With `up_from` and `up_to` (an upright part's vertical axis in each image), Q is instead the
// rotation taking the whitened up_from onto the whitened up_to, followed by the reflection
// about it when the points' Q is a reflection.
// False (and `affine` untouched) for fewer than 3 points or a hull of less than 1 px^2.
bool FitMomentAffine(const std::vector<Eigen::Vector2d>& from,
                     const std::vector<Eigen::Vector2d>& to, Eigen::Matrix<double, 2, 3>* affine,
                     const Eigen::Vector2d* up_from = nullptr,
                     const Eigen::Vector2d* up_to = nullptr);

// The 3D contact point of two proxies: the centre of their intersection when they
// intersect, else the centre of the smaller proxy's face closest to the bigger one.
Eigen::Vector3d ContactPoint(const Cuboid& a, const Cuboid& b);
// The region that point is the centre of: the intersection box, else that face (a box of
// size 0 across it).
Cuboid ContactRegion(const Cuboid& a, const Cuboid& b);

// A PNG of a composite or its labels (1, 3 or 4 channels) at zlib's fastest level: compose
// writes three images per run and EncodePng's default level was a third of its CPU time.
// "" when it cannot be encoded.
std::string EncodeCompositePng(const Image& image);

// Distance between matched slot-point centres after the BFS, per slot pair (pixels).
std::vector<double> ContactGapsPx(const Composition& composition);

}  // namespace viewaware
