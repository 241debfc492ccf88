// Cuboid proxies of §3.2: initial axis-aligned cuboids lifted from each component's
// silhouette (hexagon + vanishing-point edge grouping, after Zheng et al. 2012), then the
// structure-aware fit  E = wf * Efitting + wu * Eunary + wp * Epair  (Levenberg-Marquardt).
//
// Units: Efitting is in pixels^2 (projected corners, dehomogenised); Eunary and Epair are in
// world units^2 (the annotation's unit: world (0,0,1) is the "up" point). The weights balance
// them; the paper's wf = 0.03, wu = 10, wp = 3 are the defaults.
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

// How one component's initial cuboid was obtained.
struct ProxyInit {
  std::string component;    // "type#instance"
  std::string init_method;  // "hexagon", "thin_fallback", "edge_on_fallback"
  std::string gauge;        // what fixed its depth: "ground", "reflection", "support:<name>",
                            // "side:<name>", "origin_depth"
  int sides = 0;            // sides of the silhouette approximation
  std::array<int, 3> edges_per_axis = {0, 0, 0};  // its edges grouped by vanishing point
  double fit_rms_px = 0.0;  // RMS support-line mismatch of the lifted box, pixels
  Cuboid cuboid;
};

// Lifts one cuboid per component (in component order). Parts are processed so that supports
// (On partners) and Side partners come first. Throws InputError naming the component for a
// silhouette that is too small or degenerate, or invalid options.
std::vector<ProxyInit> InitialCuboids(const ProxyInitOptions& options, const Camera& camera,
                                      const CategorySpec& spec, const ImageObject& object);

struct ProxyFitOptions {
  double fit_weight = 0.03;    // wf, per pixel^2
  double unary_weight = 10.0;  // wu, per world unit^2
  double pair_weight = 3.0;    // wp, per world unit^2
  // Per-constraint toggles: a disabled constraint adds no residual blocks.
  bool glob_reflection = true;
  bool on_ground = true;
  bool symmetry = true;
  bool on = true;
  bool side = true;
  int max_iterations = 200;                   // LM iterations
  double function_tolerance = 1e-12;          // Ceres relative cost change
  ProxyInitOptions init;                      // for the initial cuboids
  const CategorySpec* spec = nullptr;         // null: LoadCategorySpec(object->category)
  const std::vector<Cuboid>* initial = nullptr;  // null: InitialCuboids(init, ...); else one
                                                 // per component, used as given
  std::vector<SolverObserver*> observers;     // not owned; may be empty
  std::string source;                         // names the trace's source ("" = object path)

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

// Fills Component::proxy of every component of *object with its structure-aware cuboid.
// Bad options or input (too small a silhouette, an unknown category) leave the proxies
// untouched and explain in summary->message; returns IsSolutionUsable().
bool FitProxies(const ProxyFitOptions& options, const Camera& camera, ImageObject* object,
                ProxyFitSummary* summary);

// Parses "fit=0.03,unary=10,pair=3" (any subset) into the options' weights. False with a
// reason for an unknown name, a non-number or a negative weight.
bool ParseProxyWeights(const std::string& text, ProxyFitOptions* options, std::string* why);

}  // namespace viewaware
