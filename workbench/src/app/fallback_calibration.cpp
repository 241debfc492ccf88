// Stand-in for the `calib` branch's calibration (compiled only while the solver lacks it):
// the closed form R(f) of DESIGN.md per candidate f, t from the origin and up points, then
// the seven parameters refined by SmallLm. Same residual blocks and trace shape as the
// solver's: terms frame / lines / focal_prior, blocks focal / rotation / translation.
#include "app/calibration_api.h"

#if !VIEWAWARE_SOLVER_HAS_CALIBRATE

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/small_lm.h"
#include "viewaware/errors.h"

namespace viewaware {
namespace {

using app::SmallLmBlock;
using app::SmallLmOptions;
using app::SmallLmProblem;

constexpr const char* kAxisNames[3] = {"axis_x", "axis_y", "axis_z"};
constexpr const char* kAxisLetters[3] = {"x", "y", "z"};

Eigen::Vector3d Homogeneous(const Eigen::Vector2d& p) { return {p.x(), p.y(), 1.0}; }

double DefaultPrior(const CalibrationOptions& options, int width, int height) {
  return options.focal_prior > 0.0 ? options.focal_prior : 1.2 * std::max(width, height);
}

Camera CameraFromParameters(const std::vector<double>& x, int width, int height) {
  Camera camera;
  camera.focal = x[0];
  camera.euler_zyx = Eigen::Vector3d(x[1], x[2], x[3]);
  camera.translation = Eigen::Vector3d(x[4], x[5], x[6]);
  camera.width = width;
  camera.height = height;
  return camera;
}

// Signed distance of `to` from the image line through `from` and the vanishing point of
// world axis `axis`.
double AxisResidual(const Camera& camera, int axis, const Segment2d& segment) {
  const Eigen::Vector3d vanishing =
      camera.K() * camera.cam_from_world_rotation().col(axis);
  const Eigen::Vector3d line = Homogeneous(segment.from).cross(vanishing);
  const double norm = line.head<2>().norm();
  if (!(norm > 0.0)) return 0.0;
  return line.dot(Homogeneous(segment.to)) / norm;
}

struct Layout {
  bool lines = false;  // any parallel line
  bool prior = true;
};

SmallLmProblem BuildProblem(const CalibrationOptions& options, const CoordinateFrame& frame,
                            int width, int height, const Layout& layout, double prior) {
  SmallLmProblem problem;
  problem.header.stage = "calibration";
  problem.header.source = options.source;
  problem.header.terms = {{"frame", 1.0}, {"lines", options.line_weight},
                          {"focal_prior", options.focal_prior_weight}};
  problem.header.parameter_blocks = {{"focal", {"f"}},
                                     {"rotation", {"a", "b", "c"}},
                                     {"translation", {"tx", "ty", "tz"}}};
  const auto add = [&](int count, int term, const std::string& constraint,
                       const std::string& component) {
    ResidualBlockInfo info;
    info.id = static_cast<int>(problem.blocks.size());
    info.term = problem.header.terms[term].name;
    info.constraint = constraint;
    info.components = {component};
    problem.header.residual_blocks.push_back(info);
    problem.blocks.push_back({problem.residual_count, count, term});
    problem.residual_count += count;
  };
  add(2, 0, "origin", "origin");
  add(2, 0, "up", "up");
  for (int i = 0; i < 3; ++i) add(1, 0, kAxisNames[i], kAxisNames[i]);
  for (int i = 0; i < 3; ++i) {
    for (size_t k = 0; k < frame.parallel[i].size(); ++k) {
      add(1, 1, std::string("vp_") + kAxisLetters[i],
          std::string("parallel_") + kAxisLetters[i] + "#" + std::to_string(k + 1));
    }
  }
  if (layout.prior) add(1, 2, "focal_prior", "focal");
  const double axis_w = options.axis_weight, line_w = options.line_weight;
  const double prior_w = options.focal_prior_weight;
  const bool with_prior = layout.prior;
  problem.evaluate = [frame, width, height, axis_w, line_w, prior_w, prior, with_prior](
                         const std::vector<double>& x, std::vector<double>* r) {
    const Camera camera = CameraFromParameters(x, width, height);
    int k = 0;
    const Eigen::Vector2d o = camera.Project(Eigen::Vector3d::Zero()) - frame.origin;
    const Eigen::Vector2d u = camera.Project(Eigen::Vector3d::UnitZ()) - frame.up;
    (*r)[k++] = o.x(), (*r)[k++] = o.y(), (*r)[k++] = u.x(), (*r)[k++] = u.y();
    for (int i = 0; i < 3; ++i) (*r)[k++] = axis_w * AxisResidual(camera, i, frame.axes[i]);
    for (int i = 0; i < 3; ++i) {
      for (const Segment2d& segment : frame.parallel[i]) {
        (*r)[k++] = line_w * AxisResidual(camera, i, segment);
      }
    }
    if (with_prior) (*r)[k++] = prior_w * (x[0] - prior) / prior * 100.0;
    for (double& value : *r) {
      if (!std::isfinite(value)) value = 1e6;
    }
  };
  return problem;
}

double Cost(const SmallLmProblem& problem, const std::vector<double>& x, double* lines_cost) {
  std::vector<double> r(problem.residual_count);
  problem.evaluate(x, &r);
  double frame_cost = 0.0, line_cost = 0.0;
  for (const SmallLmBlock& block : problem.blocks) {
    double c = 0.0;
    for (int k = 0; k < block.count; ++k) c += 0.5 * r[block.begin + k] * r[block.begin + k];
    if (block.term == 0) frame_cost += c;
    if (block.term == 1) line_cost += c;
  }
  if (lines_cost != nullptr) *lines_cost = line_cost;
  return frame_cost;
}

// Closed-form cameras for a given f: at most 4 roots of the trigonometric quadratic, each
// with its sign choices; only those with the object in front and the axes pointing along
// the drawn directions.
std::vector<Camera> ClosedFormCameras(double focal, const CoordinateFrame& frame, int width,
                                      int height) {
  Camera base;
  base.focal = focal;
  base.width = width;
  base.height = height;
  const Eigen::Matrix3d k = base.K();
  const Eigen::Matrix3d k_inv = k.inverse();
  std::array<Eigen::Vector3d, 3> n;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d line =
        Homogeneous(frame.axes[i].from).cross(Homogeneous(frame.axes[i].to));
    n[i] = (k.transpose() * line).normalized();
  }
  Eigen::Vector3d e1 = n[2].unitOrthogonal(), e2 = n[2].cross(e1);
  const auto g = [&](double theta) {
    const Eigen::Vector3d r3 = std::cos(theta) * e1 + std::sin(theta) * e2;
    return r3.dot(n[0]) * r3.dot(n[1]) - n[0].dot(n[1]);
  };
  std::vector<double> roots;
  const int samples = 720;
  for (int s = 0; s < samples; ++s) {
    double lo = M_PI * s / samples, hi = M_PI * (s + 1) / samples;
    double g_lo = g(lo), g_hi = g(hi);
    if (g_lo == 0.0) roots.push_back(lo);
    if (g_lo * g_hi >= 0.0) continue;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi), g_mid = g(mid);
      if (g_lo * g_mid <= 0.0) {
        hi = mid;
      } else {
        lo = mid, g_lo = g_mid;
      }
    }
    roots.push_back(0.5 * (lo + hi));
  }
  std::vector<Camera> cameras;
  const Eigen::Vector3d d = k_inv * Homogeneous(frame.origin);
  const Eigen::Vector3d a = k_inv * Homogeneous(frame.up);
  for (double theta : roots) {
    for (int s3 : {1, -1}) {
      for (int s1 : {1, -1}) {
        const Eigen::Vector3d r3 = s3 * (std::cos(theta) * e1 + std::sin(theta) * e2);
        const Eigen::Vector3d r1 = s1 * r3.cross(n[0]).normalized();
        const Eigen::Vector3d r2 = r3.cross(r1);
        Eigen::Matrix3d rotation;
        rotation.col(0) = r1, rotation.col(1) = r2, rotation.col(2) = r3;
        const Eigen::Vector3d axd = a.cross(d);
        if (axd.squaredNorm() < 1e-18) continue;
        const double lambda = -axd.dot(a.cross(r3)) / axd.squaredNorm();
        if (!(lambda > 0.0) || (lambda * d + r3).z() <= 0.0) continue;
        Camera camera = base;
        camera.euler_zyx = EulerZYXFromRotation(rotation);
        camera.translation = lambda * d;
        bool along = true;
        const Eigen::Vector2d o = camera.Project(Eigen::Vector3d::Zero());
        for (int i = 0; i < 3 && along; ++i) {
          const double eps = 1e-3 * lambda;
          const Eigen::Vector2d tip = camera.Project(eps * Eigen::Vector3d::Unit(i));
          along = (tip - o).dot(frame.axes[i].direction()) > 0.0;
        }
        if (along && camera.IsFinite()) cameras.push_back(camera);
      }
    }
  }
  return cameras;
}

std::vector<double> ToParameters(const Camera& camera) {
  return {camera.focal,          camera.euler_zyx[0],   camera.euler_zyx[1],
          camera.euler_zyx[2],   camera.translation[0], camera.translation[1],
          camera.translation[2]};
}

// The best closed-form camera at f, by frame + line cost; false when none is valid.
bool BestClosedForm(const SmallLmProblem& problem, double focal, const CoordinateFrame& frame,
                    int width, int height, std::vector<double>* best, double* best_cost) {
  bool found = false;
  for (const Camera& camera : ClosedFormCameras(focal, frame, width, height)) {
    std::vector<double> x = ToParameters(camera);
    double lines = 0.0;
    const double cost = Cost(problem, x, &lines) + lines;
    if (!found || cost < *best_cost) {
      *best = x, *best_cost = cost, found = true;
    }
  }
  return found;
}

void CheckFrame(const CalibrationOptions& options, const CoordinateFrame& frame) {
  const auto finite = [](const Eigen::Vector2d& p) { return p.allFinite(); };
  if (!finite(frame.origin)) throw InputError(options.source, "origin", "non-finite point");
  if (!finite(frame.up)) throw InputError(options.source, "up", "non-finite point");
  if ((frame.up - frame.origin).norm() < 2.0) {
    throw InputError(options.source, "up", "the up point lies on the origin");
  }
  for (int i = 0; i < 3; ++i) {
    if (!finite(frame.axes[i].from) || !finite(frame.axes[i].to) ||
        frame.axes[i].direction().norm() < 2.0) {
      throw InputError(options.source, kAxisNames[i], "zero-length or non-finite segment");
    }
  }
}

}  // namespace

bool CalibrationOptions::IsValid(std::string* why) const {
  const auto fail = [why](const std::string& reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (hold_focal && !(focal_prior > 0.0)) return fail("hold_focal needs focal_prior > 0");
  if (!(focal_prior_weight >= 0.0)) return fail("focal_prior_weight must be >= 0");
  if (!(axis_weight > 0.0) || !(line_weight >= 0.0)) return fail("weights must be positive");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  return true;
}

std::string CalibrationSummary::BriefReport() const {
  std::ostringstream out;
  out << "calibration: f = " << camera.focal << " px (" << focal_source
      << (focal_determined ? "" : ", not determined by the frame") << "), rms "
      << residuals.rms_px << " px; " << solve.BriefReport("calibration");
  return out.str();
}

bool Calibrate(const CalibrationOptions& options, const CoordinateFrame& frame, int width,
               int height, CalibrationSummary* summary) {
  *summary = CalibrationSummary();
  std::string why;
  if (!options.IsValid(&why)) {
    summary->solve.termination = "FAILURE";
    summary->solve.message = "CalibrationOptions: " + why;
    return false;
  }
  CheckFrame(options, frame);
  const double prior = DefaultPrior(options, width, height);
  Layout layout;
  for (const auto& lines : frame.parallel) layout.lines = layout.lines || !lines.empty();
  layout.prior = !layout.lines && !options.hold_focal;
  SmallLmProblem problem = BuildProblem(options, frame, width, height, layout, prior);

  // Start: the best closed form over a range of f (data fixes f), or at the prior.
  std::vector<double> x;
  double best_cost = 0.0;
  bool found = false;
  if (layout.lines && !options.hold_focal) {
    for (int s = 0; s <= 60; ++s) {
      const double focal = prior * std::pow(10.0, -0.7 + 1.4 * s / 60.0);
      std::vector<double> candidate;
      double cost = 0.0;
      if (BestClosedForm(problem, focal, frame, width, height, &candidate, &cost) &&
          (!found || cost < best_cost)) {
        x = candidate, best_cost = cost, found = true;
      }
    }
  } else {
    found = BestClosedForm(problem, prior, frame, width, height, &x, &best_cost);
  }
  if (!found) {
    summary->solve.termination = "FAILURE";
    summary->solve.message = "no rotation puts the object in front of the camera with the "
                             "axes along the drawn directions";
    return false;
  }
  if (options.hold_focal) problem.constant = {true, false, false, false, false, false, false};
  SmallLmOptions lm;
  lm.max_iterations = options.max_iterations;
  lm.observers = options.observers;
  summary->solve = app::SolveSmallLm(lm, problem, &x);
  summary->camera = CameraFromParameters(x, width, height);
  summary->camera.euler_zyx =
      EulerZYXFromRotation(RotationFromEulerZYX(summary->camera.euler_zyx));
  summary->focal_source =
      options.hold_focal ? "fixed" : (layout.lines ? "vanishing_points" : "prior");
  summary->focal_determined = options.hold_focal || layout.lines;

  std::vector<double> r(problem.residual_count);
  problem.evaluate(x, &r);
  CalibrationResiduals& res = summary->residuals;
  res.origin_px = std::hypot(r[0], r[1]);
  res.up_px = std::hypot(r[2], r[3]);
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < 3; ++i) res.axis_px[i] = std::abs(r[4 + i]);
  int k = 7;
  for (int i = 0; i < 3; ++i) {
    double s = 0.0;
    for (size_t j = 0; j < frame.parallel[i].size(); ++j, ++k) s += r[k] * r[k];
    res.line_rms_px[i] = frame.parallel[i].empty() ? 0.0 : std::sqrt(s / frame.parallel[i].size());
  }
  for (int i = 0; i < k; ++i) sum += r[i] * r[i], ++count;
  res.rms_px = std::sqrt(sum / std::max(1, count));
  EvaluateA1Equations(summary->camera, frame, &res.a1_equations, &res.a1_relative);
  if (!layout.lines && !options.hold_focal) {
    summary->warnings.push_back(
        "the frame alone does not fix f: the focal prior chose it (see the focal valley)");
  }
  return summary->solve.IsSolutionUsable();
}

std::vector<FocalValleyPoint> FocalValley(const CalibrationOptions& options,
                                          const CoordinateFrame& frame, int width, int height,
                                          const std::vector<double>& focals) {
  Layout layout;
  layout.prior = false;
  for (const auto& lines : frame.parallel) layout.lines = layout.lines || !lines.empty();
  SmallLmProblem problem = BuildProblem(options, frame, width, height, layout, 1.0);
  problem.constant = {true, false, false, false, false, false, false};
  std::vector<FocalValleyPoint> points;
  for (double focal : focals) {
    FocalValleyPoint point;
    point.focal = focal;
    std::vector<double> x;
    double cost = 0.0;
    if (BestClosedForm(problem, focal, frame, width, height, &x, &cost)) {
      SmallLmOptions lm;
      lm.max_iterations = 8;
      app::SolveSmallLm(lm, problem, &x);
      point.frame_cost = Cost(problem, x, &point.line_cost);
      point.valid = true;
    }
    points.push_back(point);
  }
  return points;
}

void EvaluateA1Equations(const Camera& camera, const CoordinateFrame& frame,
                         std::array<double, 7>* equations, std::array<double, 7>* relative) {
  const Eigen::Matrix3d k = camera.K();
  const Eigen::Matrix3d rotation = camera.cam_from_world_rotation();
  const auto dot_terms = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double* value,
                            double* magnitude) {
    *value = a.dot(b);
    *magnitude = a.cwiseProduct(b).cwiseAbs().sum();
  };
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d line = Homogeneous(frame.axes[i].from).cross(Homogeneous(frame.axes[i].to));
    if (std::abs(line.z()) > 1e-12) line /= line.z();
    dot_terms(k * rotation.col(i), line, &(*equations)[i], &(*relative)[i]);
  }
  const Eigen::Vector3d kt = k * camera.translation;
  const Eigen::Vector3d kup = k * (rotation.col(2) + camera.translation);
  const std::array<std::array<double, 3>, 4> rows = {
      {{kt.x(), frame.origin.x(), kt.z()},
       {kt.y(), frame.origin.y(), kt.z()},
       {kup.x(), frame.up.x(), kup.z()},
       {kup.y(), frame.up.y(), kup.z()}}};
  for (int j = 0; j < 4; ++j) {
    (*equations)[3 + j] = rows[j][0] - rows[j][1] * rows[j][2];
    (*relative)[3 + j] = std::abs(rows[j][0]) + std::abs(rows[j][1] * rows[j][2]);
  }
  for (int j = 0; j < 7; ++j) {
    (*relative)[j] = (*relative)[j] > 0.0 ? (*equations)[j] / (*relative)[j] : 0.0;
  }
}

}  // namespace viewaware

#endif  // !VIEWAWARE_SOLVER_HAS_CALIBRATE
