// Cuboid proxies of §3.2: FitProxies lifts initial axis-aligned cuboids from each
// component's silhouette (hexagon + vanishing-point edge grouping, after Zheng et al. 2012),
// then fits the structure-aware energy  E = wf * Efitting + wu * Eunary + wp * Epair
// (Levenberg-Marquardt), which gives each component its proxy P_i.
//
// Units: Efitting compares projected corners in normalised image coordinates by default
// (K^-1 x: pixels / focal, one reading of the paper's "normalised homogeneous coordinates"),
// or in pixels (FitCoordinates::kPixels); Eunary and Epair are in world units^2 (the
// annotation's unit: world (0,0,1) is the "up" point). The weights balance them; the paper's
// wf = 0.03, wu = 10, wp = 3 are the defaults. See proxy_fit.cpp for why normalised.
// Parametrisation: six numbers per cuboid, [cx, cy, cz, log sx, log sy, log sz] (world frame):
// sizes stay positive without bounds, and LM works in relative size changes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "viewaware/camera.h"
#include "viewaware/category.h"
#include "viewaware/geometry.h"
#include "viewaware/observer.h"
#include "viewaware/scene.h"

namespace viewaware {

struct ProxyInitOptions {
  int max_sides = 6;                   // silhouette approximation: at most this many sides
  double vp_tolerance_deg = 10.0;      // an edge belongs to a vanishing point within this angle
  double thin_elongation = 6.0;        // silhouette principal-axis ratio above which a part
                                       // is treated as thin (as are ComponentType::thin parts)
  double min_polygon_area_px = 16.0;   // a smaller silhouette cannot be lifted: an error
  int max_iterations = 100;            // per-component lifting fit (Ceres LM)

  bool IsValid(std::string* why) const;
};

// How a component's initial cuboid was obtained: lifted from its hexagon, with a square
// cross-section (a thin part), with a prior on its unseen size (an edge-on part), or given
// (ProxyFitOptions::initial).
enum class InitMethod { kHexagon, kThinFallback, kEdgeOnFallback, kGiven };
const char* ToString(InitMethod method);  // "hexagon", "thin_fallback", "edge_on_fallback", "given"
bool InitMethodFromString(const std::string& name, InitMethod* method);

// How one component's initial cuboid was obtained.
struct ProxyInit {
  std::string component;    // "type#instance"
  InitMethod init_method = InitMethod::kHexagon;
  std::string gauge;        // what fixed its depth: "ground", "reflection", "support:<name>",
                            // "side:<name>", "origin_depth", "symmetry:<partner>", "given"
  int sides = 0;            // sides of the silhouette approximation
  std::array<int, 3> edges_per_axis = {0, 0, 0};  // its edges grouped by vanishing point
  double fit_rms_px = 0.0;  // RMS support-line mismatch of the lifted box, pixels
  ProxyShape shape = ProxyShape::kBox;  // the solid the box was lifted by (its bounding box)
  double taper = 1.0;           // a cylinder: the radius of its rim at the axis's + end over the - end's
  double outline_iou = 0.0;     // IoU of that solid's projected outline with the silhouette
  Cuboid cuboid;
};

enum class FitCoordinates { kNormalized, kPixels };
const char* ToString(FitCoordinates coordinates);  // "normalized", "pixels"

struct ProxyFitOptions {
  double fit_weight = 0.03;    // wf, per normalised-image unit^2 (or per pixel^2)
  double unary_weight = 10.0;  // wu, per world unit^2
  double pair_weight = 3.0;    // wp, per world unit^2
  FitCoordinates fit_coordinates = FitCoordinates::kNormalized;  // Efitting's image units
  // Per-constraint toggles: a disabled constraint adds no residual blocks.
  bool glob_reflection = true;
  bool on_ground = true;
  bool symmetry = true;
  // Symmetry ties the pair's sizes as well as its mirrored centres (the default: a mirrored
  // box keeps its size); false: the paper's Eq. (1), the centres alone (proxy_costs.h).
  bool symmetric_sizes = true;
  bool on = true;
  bool side = true;
  int max_iterations = 200;                   // LM iterations
  double function_tolerance = 1e-12;          // Ceres relative cost change
  double initial_trust_region_radius = 1e4;   // Ceres's default; larger = bolder first steps
  ProxyInitOptions init;                      // for the initial cuboids
  const CategorySpec* spec = nullptr;         // null: LoadCategorySpec(object->category)
  const std::vector<Cuboid>* initial = nullptr;  // null: lifted with `init`; else one per
                                                 // component, used as given
  std::vector<SolverObserver*> observers;     // not owned; may be empty
  std::string source;                         // names the trace's source ("" = object path)

  // False with the reason (naming the option, init.* for init's) for a value out of range.
  bool IsValid(std::string* why) const;
};

// Energies of E's terms as the paper writes them (no factor 1/2), weights included.
struct ProxyEnergies {
  double fit = 0.0, unary = 0.0, pair = 0.0;
  double total() const { return fit + unary + pair; }
};

struct ProxyFitSummary {
  SolveSummary solve;                 // of the structure-aware LM (stage "proxy_fit")
  std::vector<ProxyInit> init;        // per component, in component order
  ProxyEnergies before, after;        // at the initial cuboids and at the result
  int residual_blocks = 0;
  std::string message;                // why nothing was fitted, when so

  bool IsSolutionUsable() const { return message.empty() && solve.IsSolutionUsable(); }
  std::string BriefReport() const;
};

// Fills Component::proxy of every component of *object with its structure-aware cuboid, and
// Component::proxy_shape with the solid its initial cuboid was lifted as (ProxyInit::shape;
// kBox for every component when ProxyFitOptions::initial gives the cuboids).
// Bad options ("ProxyFitOptions: ...") or input (too small a silhouette, an unknown category)
// leave the proxies untouched, run no solve and explain in summary->message; returns
// IsSolutionUsable(). A camera with a lens's distortion (a calibration with
// CalibrationOptions::distortion) fits on the undistorted silhouettes through the pinhole
// camera, so that the cuboids project (Camera::Project) onto the distorted ones.
bool FitProxies(const ProxyFitOptions& options, const Camera& camera, ImageObject* object,
                ProxyFitSummary* summary);

// Parses "fit=0.03,unary=10,pair=3" (any subset) into the options' weights. False with a
// reason for an unknown name, a non-number or a negative weight.
bool ParseProxyWeights(const std::string& text, ProxyFitOptions* options, std::string* why);

}  // namespace viewaware
