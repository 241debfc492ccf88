// The 3D conjoin of §3.3 (Eq. 2):  wc * Ec + ws * Es + wt * Et  over s_i, t_i per proxy.
//   Ec = sum over matched slot pairs (i, j) of |T_i p_i - T_j p_j|^2
//        + wl (|s_i l_i - s_j ll_j|^2 + |s_i ll_i - s_j l_j|^2)     (the paper: wl = 1)
//   Es = sum_i |s_i - 1|^2,  Et = sum_i |t_i|^2
// with T_i p = s_i (p - c_i) + c_i + t_i, c_i and l_i the centre and size of proxy i, p_i its
// slot's contact point and ll_i the size its slot recorded for the partner in its own image.
// Levenberg-Marquardt through the instrumented problem (stage "conjoin").
#include <ceres/ceres.h>

#include <cmath>
#include <limits>

#include "compose/compose_internal.h"
#include "trace/instrumented_problem.h"
#include "viewaware/compose.h"

namespace viewaware {
namespace {

constexpr int kContactTerm = 0, kScaleTerm = 1, kTranslationTerm = 2;
constexpr int kBlockSize = 6;  // sx, sy, sz, tx, ty, tz

// A part's effective s and t from its block [s, t] (t mirrored in x when `mirror`).
template <typename T>
void PartTransform(const T* block, bool mirror, T* s, T* t) {
  for (int k = 0; k < 3; ++k) s[k] = block[k];
  t[0] = mirror ? -block[3] : block[3];
  t[1] = block[4];
  t[2] = block[5];
}

// sqrt(w) * (T_i p_i - T_j p_j).
struct ContactCost {
  Eigen::Vector3d p_i, c_i, p_j, c_j;
  bool mirror_i, mirror_j;
  double sqrt_w;
  template <typename T>
  bool operator()(const T* bi, const T* bj, T* r) const {
    T si[3], ti[3], sj[3], tj[3];
    PartTransform(bi, mirror_i, si, ti);
    PartTransform(bj, mirror_j, sj, tj);
    for (int k = 0; k < 3; ++k) {
      const T a = si[k] * (p_i[k] - c_i[k]) + c_i[k] + ti[k];
      const T b = sj[k] * (p_j[k] - c_j[k]) + c_j[k] + tj[k];
      r[k] = sqrt_w * (a - b);
    }
    return true;
  }
  static ceres::CostFunction* Create(const ContactCost& cost) {
    return new ceres::AutoDiffCostFunction<ContactCost, 3, kBlockSize, kBlockSize>(
        new ContactCost(cost));
  }
};

// sqrt(w) * (s_i * size_i - s_j * size_j).
struct SizeCost {
  Eigen::Vector3d size_i, size_j;
  double sqrt_w;
  template <typename T>
  bool operator()(const T* bi, const T* bj, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = sqrt_w * (bi[k] * size_i[k] - bj[k] * size_j[k]);
    return true;
  }
  static ceres::CostFunction* Create(const SizeCost& cost) {
    return new ceres::AutoDiffCostFunction<SizeCost, 3, kBlockSize, kBlockSize>(
        new SizeCost(cost));
  }
};

// sqrt(ws) * (s - 1) or sqrt(wt) * t.
struct PriorCost {
  int offset;  // 0: s, 3: t
  double target;
  double sqrt_w;
  template <typename T>
  bool operator()(const T* b, T* r) const {
    for (int k = 0; k < 3; ++k) r[k] = sqrt_w * (b[offset + k] - target);
    return true;
  }
  static ceres::CostFunction* Create(const PriorCost& cost) {
    return new ceres::AutoDiffCostFunction<PriorCost, 3, kBlockSize>(new PriorCost(cost));
  }
};

std::string PairLabel(const Composition& c, const SlotPair& pair) {
  return c.components[pair.a].name + "/" + c.components[pair.b].name;
}

}  // namespace

namespace internal {

int AssignConjoinBlocks(Composition* composition) {
  std::vector<ComposedComponent>& parts = composition->components;
  for (ComposedComponent& part : parts) {
    part.block = -1;
    part.mirrored = false;
  }
  int blocks = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].block >= 0) continue;
    parts[i].block = blocks++;
    bool symmetric = false;
    for (const PairwiseConstraint& pair : composition->category.pairwise) {
      symmetric |= pair.constraint == ConstraintType::kSymmetry && pair.a == parts[i].type &&
                   pair.b == parts[i].type && pair.plane == Plane::kYZ;
    }
    if (!symmetric) continue;
    // Its mirror image: the unassigned part of the same type nearest its mirrored centre.
    Eigen::Vector3d mirrored = parts[i].proxy.center;
    mirrored.x() = -mirrored.x();
    int best = -1;
    double best_distance = std::numeric_limits<double>::infinity();
    for (size_t j = i + 1; j < parts.size(); ++j) {
      if (parts[j].block >= 0 || parts[j].type != parts[i].type) continue;
      const double d = (parts[j].proxy.center - mirrored).norm();
      if (d < best_distance) {
        best_distance = d;
        best = static_cast<int>(j);
      }
    }
    if (best >= 0) {
      parts[best].block = parts[i].block;
      parts[best].mirrored = true;
    }
  }
  return blocks;
}

}  // namespace internal

ConjoinEnergies EvaluateConjoinEnergies(const ConjoinWeights& weights,
                                        const Composition& composition) {
  ConjoinEnergies e;
  const auto& parts = composition.components;
  for (const SlotPair& pair : composition.pairs) {
    const ComposedComponent& a = parts[pair.a];
    const ComposedComponent& b = parts[pair.b];
    const Slot& sa = a.slots[pair.slot_a];
    const Slot& sb = b.slots[pair.slot_b];
    e.contact += (internal::TransformPoint(a, sa.contact_point) -
                  internal::TransformPoint(b, sb.contact_point))
                     .squaredNorm();
    e.contact += weights.size *
                 (a.scale.cwiseProduct(a.proxy.size) - b.scale.cwiseProduct(sb.partner_size))
                     .squaredNorm();
    e.contact += weights.size *
                 (a.scale.cwiseProduct(sa.partner_size) - b.scale.cwiseProduct(b.proxy.size))
                     .squaredNorm();
  }
  for (const ComposedComponent& part : parts) {
    e.scale += (part.scale - Eigen::Vector3d::Ones()).squaredNorm();
    e.translation += part.translation.squaredNorm();
  }
  e.contact *= weights.contact;
  e.scale *= weights.scale;
  e.translation *= weights.translation;
  return e;
}

bool ConjoinProxies(const ComposeOptions& options, Composition* composition) {
  std::vector<ComposedComponent>& parts = composition->components;
  int blocks = 0;
  for (const ComposedComponent& part : parts) blocks = std::max(blocks, part.block + 1);
  if (blocks == 0 && !parts.empty()) blocks = internal::AssignConjoinBlocks(composition);
  std::vector<std::array<double, kBlockSize>> values(blocks, {1, 1, 1, 0, 0, 0});
  for (ComposedComponent& part : parts) {
    part.scale = Eigen::Vector3d::Ones();
    part.translation = Eigen::Vector3d::Zero();
  }
  composition->before = EvaluateConjoinEnergies(options.weights, *composition);

  internal::InstrumentedProblem problem;
  problem.AddTerm("contact", options.weights.contact);
  problem.AddTerm("scale", options.weights.scale);
  problem.AddTerm("translation", options.weights.translation);
  for (int b = 0; b < blocks; ++b) {
    std::string name;
    for (const ComposedComponent& part : parts) {
      if (part.block == b) name += (name.empty() ? "" : "+") + part.name;
    }
    problem.AddParameterBlock(values[b].data(), kBlockSize, name,
                              {"sx", "sy", "sz", "tx", "ty", "tz"});
  }
  const double sqrt_wc = std::sqrt(options.weights.contact);
  const double sqrt_wc_size = std::sqrt(options.weights.contact * options.weights.size);
  for (size_t k = 0; k < composition->pairs.size(); ++k) {
    const SlotPair& pair = composition->pairs[k];
    const ComposedComponent& a = parts[pair.a];
    const ComposedComponent& b = parts[pair.b];
    if (a.block == b.block) {
      composition->warnings.push_back("slot pair " + PairLabel(*composition, pair) +
                                      " joins two mirrored parts; not conjoined");
      continue;
    }
    const Slot& sa = a.slots[pair.slot_a];
    const Slot& sb = b.slots[pair.slot_b];
    const std::vector<double*> blocks_ab = {values[a.block].data(), values[b.block].data()};
    const std::vector<std::string> names = {a.name, b.name};
    const std::string tag = "#" + std::to_string(k);
    problem.AddResidualBlock(
        ContactCost::Create({sa.contact_point, a.proxy.center, sb.contact_point,
                             b.proxy.center, a.mirrored, b.mirrored, sqrt_wc}),
        nullptr, blocks_ab, kContactTerm, "contact_point" + tag, names);
    if (options.weights.size > 0.0) {
      problem.AddResidualBlock(SizeCost::Create({a.proxy.size, sb.partner_size, sqrt_wc_size}),
                               nullptr, blocks_ab, kContactTerm, "size" + tag, names);
      problem.AddResidualBlock(SizeCost::Create({sa.partner_size, b.proxy.size, sqrt_wc_size}),
                               nullptr, blocks_ab, kContactTerm, "partner_size" + tag, names);
    }
  }
  const double sqrt_ws = std::sqrt(options.weights.scale);
  const double sqrt_wt = std::sqrt(options.weights.translation);
  for (const ComposedComponent& part : parts) {
    // t's prior is mirror-invariant (|t|^2), so a mirrored part uses its block as is.
    problem.AddResidualBlock(PriorCost::Create({0, 1.0, sqrt_ws}), nullptr,
                             {values[part.block].data()}, kScaleTerm, "scale", {part.name});
    problem.AddResidualBlock(PriorCost::Create({3, 0.0, sqrt_wt}), nullptr,
                             {values[part.block].data()}, kTranslationTerm, "translation",
                             {part.name});
  }

  if (options.hold_base) {
    for (const ComposedComponent& part : parts) {
      if (part.source == 0) problem.problem().SetParameterBlockConstant(values[part.block].data());
    }
  }
  ceres::Solver::Options solver;
  solver.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-12;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.logging_type = ceres::SILENT;
  solver.num_threads = 1;
  composition->solve =
      problem.Solve(solver, "conjoin", composition->spec_path, options.observers);

  for (ComposedComponent& part : parts) {
    const auto& v = values[part.block];
    PartTransform(v.data(), part.mirrored, part.scale.data(), part.translation.data());
    part.conjoined.size = part.scale.cwiseProduct(part.proxy.size);
    part.conjoined.center = part.proxy.center + part.translation;
    part.depth = composition->base_camera.Depth(part.conjoined.center);
  }
  composition->after = EvaluateConjoinEnergies(options.weights, *composition);
  return composition->solve.IsSolutionUsable();
}

}  // namespace viewaware
