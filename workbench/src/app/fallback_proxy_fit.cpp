// Stand-in for the `proxies` branch's structure-aware fit (compiled only while the solver
// lacks FitProxies): the energy of §3.2, E = wf Efitting + wu Eunary + wp Epair, with the
// same parametrisation ([cx, cy, cz, log sx, log sy, log sz]), residual blocks and trace shape
// as the solver's, minimised by SmallLm instead of Ceres.
#include "viewaware/proxies.h"

#if !VIEWAWARE_SOLVER_HAS_FITPROXIES

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "app/small_lm.h"
#include "viewaware/errors.h"

namespace viewaware {
namespace {

constexpr int kBlock = 6;

Cuboid CuboidAt(const std::vector<double>& x, int i) {
  Cuboid c;
  c.center = Eigen::Vector3d(x[kBlock * i], x[kBlock * i + 1], x[kBlock * i + 2]);
  c.size = Eigen::Vector3d(std::exp(x[kBlock * i + 3]), std::exp(x[kBlock * i + 4]),
                           std::exp(x[kBlock * i + 5]));
  return c;
}

std::vector<int> OfType(const ImageObject& object, const std::string& type) {
  std::vector<int> out;
  for (size_t i = 0; i < object.components.size(); ++i) {
    if (object.components[i].type == type) out.push_back(static_cast<int>(i));
  }
  return out;
}

// One residual block: which cuboids, how many residuals, and how to compute them.
struct Block {
  int term = 0;
  std::string constraint;
  std::vector<int> cuboids;
  int count = 0;
  std::function<void(const std::vector<double>& x, double* r)> residuals;
};

}  // namespace

bool ProxyFitOptions::IsValid(std::string* why) const {
  const auto fail = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (!(fit_weight >= 0.0) || !(unary_weight >= 0.0) || !(pair_weight >= 0.0)) {
    return fail("weights must be >= 0");
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  return init.IsValid(why);
}

std::string ProxyFitSummary::BriefReport() const {
  if (!message.empty()) return "proxy_fit: " + message;
  std::ostringstream out;
  out << solve.BriefReport("proxy_fit") << "; E " << before.total() << " -> " << after.total();
  return out.str();
}

bool ParseProxyWeights(const std::string& text, ProxyFitOptions* options, std::string* why) {
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const size_t eq = item.find('=');
    const std::string name = item.substr(0, eq);
    double value = 0.0;
    try {
      if (eq == std::string::npos) throw std::invalid_argument("no value");
      size_t used = 0;
      value = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      if (why != nullptr) *why = "'" + item + "': expected NAME=NUMBER";
      return false;
    }
    if (value < 0.0) {
      if (why != nullptr) *why = "'" + item + "': a weight must be >= 0";
      return false;
    }
    if (name == "fit") {
      options->fit_weight = value;
    } else if (name == "unary") {
      options->unary_weight = value;
    } else if (name == "pair") {
      options->pair_weight = value;
    } else {
      if (why != nullptr) *why = "unknown weight '" + name + "': valid names are fit, unary, pair";
      return false;
    }
  }
  return true;
}

bool FitProxies(const ProxyFitOptions& options, const Camera& camera, ImageObject* object,
                ProxyFitSummary* summary) {
  *summary = ProxyFitSummary();
  std::string why;
  if (!options.IsValid(&why)) {
    summary->message = "ProxyFitOptions: " + why;
    return false;
  }
  const int n = static_cast<int>(object->components.size());
  if (n == 0) {
    summary->message = "the object has no components";
    return false;
  }
  CategorySpec loaded;
  const CategorySpec* spec = options.spec;
  std::vector<Cuboid> initial;
  try {
    if (spec == nullptr) {
      loaded = LoadCategorySpec(object->category);
      spec = &loaded;
    }
    if (options.initial != nullptr) {
      initial = *options.initial;
      if (static_cast<int>(initial.size()) != n) {
        summary->message = "ProxyFitOptions: initial holds " + std::to_string(initial.size()) +
                           " cuboids for " + std::to_string(n) + " components";
        return false;
      }
      for (int i = 0; i < n; ++i) {
        ProxyInit given;
        given.component = object->components[i].name();
        given.init_method = given.gauge = "given";
        given.cuboid = initial[i];
        summary->init.push_back(given);
      }
    } else {
      summary->init = InitialCuboids(options.init, camera, *spec, *object);
      for (const ProxyInit& init : summary->init) initial.push_back(init.cuboid);
    }
  } catch (const InputError& e) {
    summary->message = e.what();
    return false;
  }

  const double sf = std::sqrt(options.fit_weight), su = std::sqrt(options.unary_weight);
  const double sp = std::sqrt(options.pair_weight);
  std::vector<Block> blocks;
  for (int i = 0; i < n; ++i) {
    std::array<Eigen::Vector2d, 8> target;
    for (int k = 0; k < 8; ++k) target[k] = camera.Project(initial[i].Corner(k));
    blocks.push_back({0, "fit", {i}, 16, [i, target, camera, sf](const auto& x, double* r) {
                        const Cuboid c = CuboidAt(x, i);
                        for (int k = 0; k < 8; ++k) {
                          const Eigen::Vector2d d = camera.Project(c.Corner(k)) - target[k];
                          r[2 * k] = sf * d.x(), r[2 * k + 1] = sf * d.y();
                        }
                      }});
  }
  for (const UnaryConstraint& unary : spec->unary) {
    for (int i : OfType(*object, unary.type)) {
      if (unary.constraint == ConstraintType::kGlobReflection && options.glob_reflection) {
        blocks.push_back({1, "GlobReflection", {i}, 1, [i, su](const auto& x, double* r) {
                            r[0] = su * x[kBlock * i];
                          }});
      } else if (unary.constraint == ConstraintType::kOnGround && options.on_ground) {
        // The four bottom corners all lie at the bottom face's height.
        blocks.push_back({1, "OnGround", {i}, 1, [i, su](const auto& x, double* r) {
                            const Cuboid c = CuboidAt(x, i);
                            r[0] = 2.0 * su * c.min_corner().z();
                          }});
      }
    }
  }
  for (const PairwiseConstraint& pair : spec->pairwise) {
    const std::vector<int> as = OfType(*object, pair.a), bs = OfType(*object, pair.b);
    if (pair.constraint == ConstraintType::kSymmetry && options.symmetry) {
      const int axis = PlaneNormalAxis(pair.plane);
      std::vector<std::pair<int, int>> added;
      for (int i : as) {
        int best = -1;
        double best_distance = std::numeric_limits<double>::infinity();
        Eigen::Vector3d mirrored = initial[i].center;
        mirrored[axis] = -mirrored[axis];
        for (int j : bs) {
          const double d = (mirrored - initial[j].center).norm();
          if (j != i && d < best_distance) best = j, best_distance = d;
        }
        if (best < 0) continue;
        const std::pair<int, int> key{std::min(i, best), std::max(i, best)};
        if (std::find(added.begin(), added.end(), key) != added.end()) continue;
        added.push_back(key);
        blocks.push_back({2, "Symmetry", {i, best}, 3,
                          [i, j = best, axis, sp](const auto& x, double* r) {
                            for (int k = 0; k < 3; ++k) {
                              const double ci = k == axis ? -x[kBlock * i + k] : x[kBlock * i + k];
                              r[k] = sp * (ci - x[kBlock * j + k]);
                            }
                          }});
      }
    } else if (pair.constraint == ConstraintType::kOn && options.on) {
      for (int i : as) {
        for (int j : bs) {
          if (i == j) continue;
          blocks.push_back({2, "On", {i, j}, 1, [i, j, sp](const auto& x, double* r) {
                              r[0] = sp * (CuboidAt(x, i).min_corner().z() -
                                           CuboidAt(x, j).max_corner().z());
                            }});
        }
      }
    } else if (pair.constraint == ConstraintType::kSide && options.side) {
      for (int i : as) {
        for (int j : bs) {
          if (i == j) continue;
          const Eigen::Vector3d d = initial[j].center - initial[i].center;
          const int axis = std::abs(d.x()) >= std::abs(d.y()) ? 0 : 1;
          const double sign = d[axis] >= 0.0 ? 1.0 : -1.0;
          blocks.push_back({2, "Side", {i, j}, 1, [i, j, axis, sign, sp](const auto& x, double* r) {
                              const Cuboid a = CuboidAt(x, i), b = CuboidAt(x, j);
                              r[0] = sp * ((a.center[axis] + sign * 0.5 * a.size[axis]) -
                                           (b.center[axis] - sign * 0.5 * b.size[axis]));
                            }});
        }
      }
    }
  }

  app::SmallLmProblem problem;
  problem.header.stage = "proxy_fit";
  problem.header.source = options.source.empty() ? object->source_path : options.source;
  problem.header.terms = {{"fit", options.fit_weight},
                          {"unary", options.unary_weight},
                          {"pair", options.pair_weight}};
  for (int i = 0; i < n; ++i) {
    problem.header.parameter_blocks.push_back(
        {object->components[i].name(), {"cx", "cy", "cz", "log_sx", "log_sy", "log_sz"}});
  }
  for (const Block& block : blocks) {
    ResidualBlockInfo info;
    info.id = static_cast<int>(problem.blocks.size());
    info.term = problem.header.terms[block.term].name;
    info.constraint = block.constraint;
    for (int c : block.cuboids) info.components.push_back(object->components[c].name());
    problem.header.residual_blocks.push_back(info);
    problem.blocks.push_back({problem.residual_count, block.count, block.term});
    problem.residual_count += block.count;
  }
  problem.evaluate = [&blocks, &problem](const std::vector<double>& x, std::vector<double>* r) {
    for (size_t b = 0; b < blocks.size(); ++b) {
      blocks[b].residuals(x, r->data() + problem.blocks[b].begin);
    }
  };
  summary->residual_blocks = static_cast<int>(blocks.size());

  std::vector<double> x(kBlock * n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      x[kBlock * i + k] = initial[i].center[k];
      x[kBlock * i + 3 + k] = std::log(initial[i].size[k]);
    }
  }
  const auto energies = [&](const std::vector<double>& at) {
    std::vector<double> r(problem.residual_count);
    problem.evaluate(at, &r);
    ProxyEnergies e;
    for (const app::SmallLmBlock& block : problem.blocks) {
      double s = 0.0;
      for (int k = 0; k < block.count; ++k) s += r[block.begin + k] * r[block.begin + k];
      (block.term == 0 ? e.fit : block.term == 1 ? e.unary : e.pair) += s;
    }
    return e;
  };
  summary->before = energies(x);
  app::SmallLmOptions lm;
  lm.max_iterations = options.max_iterations;
  lm.function_tolerance = std::max(options.function_tolerance, 1e-12);
  lm.observers = options.observers;
  summary->solve = app::SolveSmallLm(lm, problem, &x);
  summary->after = energies(x);
  if (!summary->solve.IsSolutionUsable()) return false;
  for (int i = 0; i < n; ++i) object->components[i].proxy = CuboidAt(x, i);
  return true;
}

}  // namespace viewaware

#endif  // !VIEWAWARE_SOLVER_HAS_FITPROXIES
