// Structure-aware 3D proxy fitting (§3.2):
//   E(P_1..P_N) = wf Efitting + wu Eunary + wp Epair, minimised by Levenberg-Marquardt.
//
// Where the paper is silent or ambiguous, and what this implementation chose:
// - Units. Eunary and Epair are squared distances in world units (the annotation's unit,
//   world (0,0,1) = the "up" point). Efitting compares the dehomogenised projections of the
//   corners; "normalised homogeneous coordinates" is read as normalised image coordinates,
//   K^-1 x = (pixels - principal point) / f, by default (FitCoordinates::kNormalized), and in
//   pixels as the alternative (kPixels). Why: with pixels and the paper's weights, 1 px of
//   corner motion costs as much as ~1 % of the object height of On gap, so the fit could not
//   close gaps of a few % (measured on the demo set: On 2 %, Symmetry 2.4 % of the height
//   after the fit, centre error worse than the initial cuboids). In normalised coordinates
//   (1 unit = f pixels) the structure terms dominate, as the paper's results show them met,
//   while Efitting still holds each box to its silhouette. The weights are kept as given.
//   Efitting alone leaves each box free to scale about the camera centre (its image does
//   not change), so the structure terms are what fix each box's depth.
// - Parametrisation: [cx, cy, cz, log sx, log sy, log sz] per cuboid (sizes positive without
//   bounds; LM steps are relative size changes).
// - OnGround sums the 4 bottom corners' squared heights (all equal for an axis-aligned box).
// - GlobReflection uses the yz plane (x = 0), as the paper's chair example does.
// - Symmetry between instances of one type: each instance is paired with the other instance
//   whose mirrored centre (initial cuboids) is nearest; each unordered pair once. Between two
//   types: each a-instance with its nearest mirrored b-instance. Deviation: the pair's sizes
//   are tied too (ProxyFitOptions::symmetric_sizes; SymmetryCost in proxy_costs.h).
// - On(a, b) with several b instances (a seat on four legs): one residual per (a, b_instance).
// - Side(a, b): the facing side faces (x or y, never z) are chosen once from the initial
//   cuboids: the horizontal axis along which the two boxes are most separated (gap minus
//   half sizes), and which side a lies on.
// - Energies in the summary are the paper's E (no factor 1/2); traces carry Ceres's 0.5 |r|^2.
#include <ceres/ceres.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "trace/instrumented_problem.h"
#include "proxies/proxy_costs.h"
#include "proxies/proxy_init.h"
#include "proxies/proxy_internal.h"
#include "viewaware/errors.h"
#include "viewaware/proxies.h"

namespace viewaware {
namespace {

using internal::ComponentName;
using internal::kCuboidParameters;

constexpr int kFitTerm = 0, kUnaryTerm = 1, kPairTerm = 2;

ProxyEnergies Energies(const internal::InstrumentedProblem& problem) {
  std::vector<double> terms;
  problem.EvaluateBlocks(nullptr, &terms, nullptr);
  ProxyEnergies e;
  e.fit = 2.0 * terms[kFitTerm];
  e.unary = 2.0 * terms[kUnaryTerm];
  e.pair = 2.0 * terms[kPairTerm];
  return e;
}

// The horizontal axis (0 = x, 1 = y) along which a stands beside b, and the side: +1 when a
// lies on b's + side.
void FacingSides(const Cuboid& a, const Cuboid& b, int* axis, int* sign) {
  double best = -std::numeric_limits<double>::infinity();
  *axis = 0;
  for (int k = 0; k < 2; ++k) {
    const double gap = std::abs(a.center[k] - b.center[k]) - 0.5 * (a.size[k] + b.size[k]);
    if (gap > best) {
      best = gap;
      *axis = k;
    }
  }
  *sign = a.center[*axis] >= b.center[*axis] ? 1 : -1;
}

}  // namespace

const char* ToString(FitCoordinates coordinates) {
  return coordinates == FitCoordinates::kPixels ? "pixels" : "normalized";
}

bool ProxyFitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  for (const auto& [name, w] : {std::pair<const char*, double>{"fit_weight", fit_weight},
                                {"unary_weight", unary_weight},
                                {"pair_weight", pair_weight}}) {
    if (!(std::isfinite(w) && w >= 0.0)) return fail(std::string(name) + " must be >= 0");
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(function_tolerance > 0.0)) return fail("function_tolerance must be > 0");
  if (!(initial_trust_region_radius > 0.0)) {
    return fail("initial_trust_region_radius must be > 0");
  }
  for (SolverObserver* observer : observers) {
    if (observer == nullptr) return fail("observers must not hold null pointers");
  }
  return init.IsValid(why);
}

std::string ProxyFitSummary::BriefReport() const {
  if (!message.empty()) return "proxy_fit: not run: " + message;
  char energies[160];
  std::snprintf(energies, sizeof(energies),
                "; E %.4g -> %.4g (fit %.3g, unary %.3g, pair %.3g); %d residual blocks",
                before.total(), after.total(), after.fit, after.unary, after.pair,
                residual_blocks);
  return solve.BriefReport("proxy_fit") + energies;
}

bool ParseProxyWeights(const std::string& text, ProxyFitOptions* options, std::string* why) {
  std::stringstream stream(text);
  std::string item;
  ProxyFitOptions parsed = *options;
  while (std::getline(stream, item, ',')) {
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) {
      if (why) *why = "'" + item + "': expected NAME=VALUE (names: fit, unary, pair)";
      return false;
    }
    const std::string name = item.substr(0, eq), value_text = item.substr(eq + 1);
    char* end = nullptr;
    const double value = std::strtod(value_text.c_str(), &end);
    if (value_text.empty() || *end != '\0' || !std::isfinite(value) || value < 0.0) {
      if (why) *why = "'" + item + "': the weight must be a number >= 0";
      return false;
    }
    if (name == "fit") {
      parsed.fit_weight = value;
    } else if (name == "unary") {
      parsed.unary_weight = value;
    } else if (name == "pair") {
      parsed.pair_weight = value;
    } else {
      if (why) *why = "'" + name + "': unknown weight (names: fit, unary, pair)";
      return false;
    }
  }
  *options = parsed;
  return true;
}

namespace internal {

ceres::Solver::Options ProxyFitSolverOptions(const ProxyFitOptions& options) {
  ceres::Solver::Options solver_options;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.initial_trust_region_radius = options.initial_trust_region_radius;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.logging_type = ceres::SILENT;
  return solver_options;
}

}  // namespace internal

// ---------------------------------------------------------------------------------------
// The structure-aware fit, step by step: the initial cuboids, then E's three terms.

namespace {

// The category spec: options.spec, else the built-in or file spec of the object's category
// (into *loaded). False with the reason in *why.
const CategorySpec* SpecOf(const ProxyFitOptions& options, const ImageObject& object,
                           CategorySpec* loaded, std::string* why) {
  if (options.spec != nullptr) return options.spec;
  try {
    *loaded = LoadCategorySpec(object.category);
  } catch (const InputError& e) {
    *why = e.what();
    return nullptr;
  }
  return loaded;
}

// The initial cuboids: options.initial as given (InitMethod::kGiven), else lifted from the
// silhouettes (§3.2). False with the reason in summary->message.
bool InitialBoxes(const ProxyFitOptions& options, const Camera& camera, const CategorySpec& spec,
                  const ImageObject& object, ProxyFitSummary* summary,
                  std::vector<Cuboid>* initial) {
  const int n = static_cast<int>(object.components.size());
  if (options.initial == nullptr) {
    if (!internal::InitialCuboids(options.init, camera, spec, object, &summary->init,
                                  &summary->message)) {
      return false;
    }
    for (const ProxyInit& init : summary->init) initial->push_back(init.cuboid);
  } else {
    if (static_cast<int>(options.initial->size()) != n) {
      summary->message = "ProxyFitOptions: initial holds " +
                         std::to_string(options.initial->size()) + " cuboids for " +
                         std::to_string(n) + " components";
      return false;
    }
    *initial = *options.initial;
    for (int i = 0; i < n; ++i) {
      ProxyInit given;
      given.component = ComponentName(object.components[i]);
      given.init_method = InitMethod::kGiven;
      given.gauge = "given";
      given.cuboid = (*initial)[i];
      summary->init.push_back(given);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!((*initial)[i].size.minCoeff() > 0.0) || !(*initial)[i].center.allFinite()) {
      summary->message = "initial cuboid of " + ComponentName(object.components[i]) +
                         " has a non-positive or non-finite size";
      return false;
    }
  }
  return true;
}

// E = wf Efitting + wu Eunary + wp Epair over one parameter block per cuboid.
struct StructureAwareProblem {
  internal::InstrumentedProblem problem;
  std::vector<std::array<double, kCuboidParameters>> parameters;
  std::vector<std::string> names;
  double sqrt_wf = 1.0, sqrt_wu = 1.0, sqrt_wp = 1.0;

  StructureAwareProblem(const ProxyFitOptions& options, const ImageObject& object,
                        const std::vector<Cuboid>& initial)
      : parameters(initial.size()),
        names(initial.size()),
        sqrt_wf(std::sqrt(options.fit_weight)),
        sqrt_wu(std::sqrt(options.unary_weight)),
        sqrt_wp(std::sqrt(options.pair_weight)) {
    problem.AddTerm("fit", options.fit_weight);
    problem.AddTerm("unary", options.unary_weight);
    problem.AddTerm("pair", options.pair_weight);
    for (size_t i = 0; i < initial.size(); ++i) {
      names[i] = ComponentName(object.components[i]);
      internal::CuboidToParameters(initial[i], parameters[i].data());
      problem.AddParameterBlock(parameters[i].data(), kCuboidParameters, names[i],
                                {"cx", "cy", "cz", "log_sx", "log_sy", "log_sz"});
    }
  }

  void AddPair(ceres::CostFunction* cost, int i, int j, const char* constraint) {
    problem.AddResidualBlock(cost, nullptr, {parameters[i].data(), parameters[j].data()}, kPairTerm,
                             constraint, {names[i], names[j]});
  }
};

// Efitting: each cuboid's projected corners against its initial cuboid's, in the units of
// options.fit_coordinates (normalised: K^-1 M = [R | t]).
void AddFittingTerm(const ProxyFitOptions& options, const Camera& camera,
                    const std::vector<Cuboid>& initial, StructureAwareProblem* p) {
  const Eigen::Matrix<double, 3, 4> m = options.fit_coordinates == FitCoordinates::kPixels
                                            ? camera.ProjectionMatrix()
                                            : camera.K().inverse() * camera.ProjectionMatrix();
  for (size_t i = 0; i < initial.size(); ++i) {
    std::array<Eigen::Vector2d, 8> corners;  // in the units of m
    for (int k = 0; k < 8; ++k) corners[k] = (m * initial[i].Corner(k).homogeneous()).hnormalized();
    p->problem.AddResidualBlock(internal::CornerFittingCost::Create(m, corners, p->sqrt_wf),
                                nullptr, {p->parameters[i].data()}, kFitTerm, "fit", {p->names[i]});
  }
}

// Eunary: GlobReflection (the yz plane) and OnGround, as the spec and the toggles say.
void AddUnaryTerm(const ProxyFitOptions& options, const CategorySpec& spec,
                  const ImageObject& object, StructureAwareProblem* p) {
  for (const UnaryConstraint& unary : spec.unary) {
    for (int i : internal::ComponentsOfType(object, unary.type)) {
      double* block = p->parameters[i].data();
      if (unary.constraint == ConstraintType::kGlobReflection && options.glob_reflection) {
        p->problem.AddResidualBlock(
            internal::GlobReflectionCost::Create(PlaneNormalAxis(Plane::kYZ), p->sqrt_wu), nullptr,
            {block}, kUnaryTerm, "GlobReflection", {p->names[i]});
      } else if (unary.constraint == ConstraintType::kOnGround && options.on_ground) {
        p->problem.AddResidualBlock(internal::OnGroundCost::Create(p->sqrt_wu), nullptr, {block},
                                    kUnaryTerm, "OnGround", {p->names[i]});
      }
    }
  }
}

// Symmetry: each a-instance with the b-instance nearest its mirrored centre (initial
// cuboids); between instances of one type, each unordered pair once.
void AddSymmetryPairs(const PairwiseConstraint& pair, const std::vector<int>& as,
                      const std::vector<int>& bs, const std::vector<Cuboid>& initial,
                      bool sizes, StructureAwareProblem* p) {
  const int axis = PlaneNormalAxis(pair.plane);
  std::vector<std::pair<int, int>> added;
  for (int i : as) {
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    Eigen::Vector3d mirrored = initial[i].center;
    mirrored[axis] = -mirrored[axis];
    for (int j : bs) {
      if (j == i) continue;
      const double d = (mirrored - initial[j].center).norm();
      if (d < best_distance) {
        best_distance = d;
        best = j;
      }
    }
    if (best < 0) continue;
    const std::pair<int, int> key{std::min(i, best), std::max(i, best)};
    if (pair.a == pair.b && std::find(added.begin(), added.end(), key) != added.end()) continue;
    added.push_back(key);
    p->AddPair(internal::SymmetryCost::Create(axis, p->sqrt_wp, sizes), i, best, "Symmetry");
  }
}

// Epair: Symmetry, On (one residual per (a, b-instance)) and Side (the facing faces chosen
// once from the initial cuboids), as the spec and the toggles say.
void AddPairTerm(const ProxyFitOptions& options, const CategorySpec& spec,
                 const ImageObject& object, const std::vector<Cuboid>& initial,
                 StructureAwareProblem* p) {
  for (const PairwiseConstraint& pair : spec.pairwise) {
    const std::vector<int> as = internal::ComponentsOfType(object, pair.a);
    const std::vector<int> bs = internal::ComponentsOfType(object, pair.b);
    if (pair.constraint == ConstraintType::kSymmetry && options.symmetry) {
      AddSymmetryPairs(pair, as, bs, initial, options.symmetric_sizes, p);
      continue;
    }
    const bool on = pair.constraint == ConstraintType::kOn && options.on;
    const bool side = pair.constraint == ConstraintType::kSide && options.side;
    if (!on && !side) continue;
    for (int i : as) {
      for (int j : bs) {
        if (i == j) continue;
        if (on) {
          p->AddPair(internal::OnCost::Create(p->sqrt_wp), i, j, "On");
        } else {
          int axis = 0, sign = 1;
          FacingSides(initial[i], initial[j], &axis, &sign);
          p->AddPair(internal::SideCost::Create(axis, sign, p->sqrt_wp), i, j, "Side");
        }
      }
    }
  }
}

bool FitPinhole(const ProxyFitOptions& options, const Camera& camera, ImageObject* object,
                ProxyFitSummary* summary) {
  *summary = ProxyFitSummary();
  std::string why;
  if (!options.IsValid(&why)) {
    summary->message = "ProxyFitOptions: " + why;
    return false;
  }
  if (object->components.empty()) {
    summary->message = object->source_path + ": no components to fit";
    return false;
  }
  CategorySpec loaded;
  const CategorySpec* spec = SpecOf(options, *object, &loaded, &summary->message);
  std::vector<Cuboid> initial;
  if (spec == nullptr || !InitialBoxes(options, camera, *spec, *object, summary, &initial)) {
    return false;
  }

  StructureAwareProblem p(options, *object, initial);
  AddFittingTerm(options, camera, initial, &p);
  AddUnaryTerm(options, *spec, *object, &p);
  AddPairTerm(options, *spec, *object, initial, &p);
  summary->residual_blocks = static_cast<int>(p.problem.header().residual_blocks.size());
  summary->before = Energies(p.problem);
  summary->solve = p.problem.Solve(internal::ProxyFitSolverOptions(options), "proxy_fit",
                                   options.source.empty() ? object->source_path : options.source,
                                   options.observers);
  summary->after = Energies(p.problem);
  if (!summary->solve.IsSolutionUsable()) return false;
  for (size_t i = 0; i < object->components.size(); ++i) {
    object->components[i].proxy = internal::CuboidFromParameters(p.parameters[i].data());
    object->components[i].proxy_shape = summary->init[i].shape;
  }
  return true;
}

}  // namespace

// With a lens's distortion (the calibrated camera carries it), the silhouettes are undistorted
// (Camera::Undistort) for the fit, which then sees the pinhole camera throughout (the lifting,
// Efitting): the cuboids are world boxes, drawn through the distortion by Camera::Project.
// The object's silhouettes are restored afterwards.
bool FitProxies(const ProxyFitOptions& options, const Camera& camera, ImageObject* object,
                ProxyFitSummary* summary) {
  assert(object != nullptr && summary != nullptr && "FitProxies needs an object and a summary");
  if (!camera.HasDistortion()) return FitPinhole(options, camera, object, summary);
  Camera pinhole = camera;
  pinhole.distortion = {};
  std::vector<Polygon2d> raw;
  for (Component& component : object->components) {
    raw.push_back(component.silhouette);
    for (Eigen::Vector2d& p : component.silhouette) p = camera.Undistort(p);
  }
  struct Restore {
    ImageObject* object;
    std::vector<Polygon2d>* raw;
    ~Restore() {
      for (size_t i = 0; i < raw->size(); ++i) {
        object->components[i].silhouette = std::move((*raw)[i]);
      }
    }
  } restore{object, &raw};
  return FitPinhole(options, pinhole, object, summary);
}

}  // namespace viewaware
