// Proxy-guided warps (§3.3, 2): reference points on each component's boundary, lifted onto
// the visible faces of its proxy with its own camera, transformed by T_i and projected with
// the base camera; the affine A_i, by the proxy outlines' moments (the default) or the
// paper's least squares (WarpModel, compose.h). The direct baseline's similarity.
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "compose/compose_cv.h"
#include "compose/compose_internal.h"
#include "core/cv_bridge.h"
#include "viewaware/compose.h"

namespace viewaware {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Affine = Eigen::Matrix<double, 2, 3>;

constexpr int kMinReferencePoints = 6;  // fewer surviving points: use the proxy's corners too
// A proxy at least this tall against its narrower side is upright for the moment-matched A_i
// (its vertical axis kept). On the demo's compose cases: 1.0 (only parts at least as tall as
// wide) gives iou_median 0.881, 0.5 (robots' heads too) 0.899, every part 0.899 but wings
// turned off their plane (toy planes 0.87/0.79/0.71 -> 0.65/0.67/0.59); 0.3-0.6 are the same.
constexpr double kUprightHeightRatio = 0.5;
// The vertical axis's projected length, in units of the outline's spread along it, below
// which it is too short to set an upright part's turn (on the demo's cases it is 1.5-3.5).
constexpr double kMinWhitenedUpLength = 0.2;
// A cylinder_z or ellipsoid proxy is round about z when its x and y sizes are within this
// ratio (an oval one turns in the image as it turns about z; the demo's round parts are
// within 1.02).
constexpr double kRoundSectionRatio = 1.15;

struct Box2d {
  Vector2d lo, hi;
  Vector2d center() const { return 0.5 * (lo + hi); }
  Vector2d size() const { return hi - lo; }
};

Box2d BoundsOf(const Polygon2d& polygon) {
  Box2d box{polygon.front(), polygon.front()};
  for (const Vector2d& p : polygon) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  return box;
}

// The similarity taking box `from` onto box `to`: uniform scale (geometric mean of the width
// and height ratios), centres matched.
Affine BoxSimilarity(const Box2d& from, const Box2d& to) {
  const Vector2d a = from.size().cwiseMax(1.0), b = to.size().cwiseMax(1.0);
  const double scale = std::sqrt((b.x() / a.x()) * (b.y() / a.y()));
  Affine affine = Affine::Zero();
  affine(0, 0) = affine(1, 1) = scale;
  affine.col(2) = to.center() - scale * from.center();
  return affine;
}

const Component& SourceComponent(const Composition& c, const ComposedComponent& part) {
  return c.sources[part.source]->object.components[part.component];
}

// Direct baseline (Fig. 2(b)): the base's own component of the same name (else the union of
// its same-type components) gives the box; a type the base lacks follows the base type's box.
Affine DirectAffine(const Composition& c, const ComposedComponent& part,
                    std::vector<std::string>* warnings) {
  if (part.source == 0) return Affine::Identity();
  const ImageObject& base = c.sources[0]->object;
  const ImageObject& source = c.sources[part.source]->object;
  const Component& own = source.components[part.component];
  auto union_of_type = [](const ImageObject& object, const std::string& type,
                          const std::string& name, Box2d* box) {
    bool any = false;
    for (const Component& comp : object.components) {
      if (comp.type != type) continue;
      const Box2d b = BoundsOf(comp.silhouette);
      if (comp.name() == name) {
        *box = b;
        return true;
      }
      *box = any ? Box2d{box->lo.cwiseMin(b.lo), box->hi.cwiseMax(b.hi)} : b;
      any = true;
    }
    return any;
  };
  Box2d target;
  if (union_of_type(base, part.type, part.name, &target)) {
    Box2d from = BoundsOf(own.silhouette);
    // Matched against a union of instances: compare with the source's union of the type.
    if (base.FindComponent(part.name) < 0) union_of_type(source, part.type, "", &from);
    return BoxSimilarity(from, target);
  }
  Box2d base_box, source_box;
  if (union_of_type(base, c.category.base_type, "", &base_box) &&
      union_of_type(source, c.category.base_type, "", &source_box)) {
    return BoxSimilarity(source_box, base_box);
  }
  warnings->push_back(part.name + ": no box to paste onto in the base; left in place");
  return Affine::Identity();
}


// Area, centroid and covariance (second central moments over the area) of a simple polygon.
struct AreaMoments {
  double area = 0.0;
  Vector2d centroid = Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
};

AreaMoments PolygonMoments(const std::vector<Vector2d>& polygon) {
  AreaMoments m;
  if (polygon.size() < 3) return m;
  // Green's theorem over the edges, about the first vertex (for precision).
  const Vector2d o = polygon.front();
  double a = 0.0, ixx = 0.0, iyy = 0.0, ixy = 0.0;
  Vector2d c = Vector2d::Zero();
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Vector2d p = polygon[k] - o, q = polygon[(k + 1) % polygon.size()] - o;
    const double cross = p.x() * q.y() - q.x() * p.y();
    a += cross;
    c += (p + q) * cross;
    ixx += (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) * cross;
    iyy += (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) * cross;
    ixy += (p.x() * q.y() + 2.0 * p.x() * p.y() + 2.0 * q.x() * q.y() + q.x() * p.y()) * cross;
  }
  a *= 0.5;  // signed: the orientation cancels in every ratio below
  if (std::abs(a) < 1e-12) return m;
  c /= 6.0 * a;
  m.area = std::abs(a);
  m.centroid = o + c;
  m.covariance << ixx / (12.0 * a) - c.x() * c.x(), ixy / (24.0 * a) - c.x() * c.y(),
      ixy / (24.0 * a) - c.x() * c.y(), iyy / (12.0 * a) - c.y() * c.y();
  return m;
}

std::vector<Vector2d> ConvexHull(const std::vector<Vector2d>& points) {
  std::vector<cv::Point2f> in, hull;
  for (const Vector2d& p : points) in.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  if (in.size() >= 3) cv::convexHull(in, hull);
  std::vector<Vector2d> out;
  for (const cv::Point2f& p : hull) out.emplace_back(p.x, p.y);
  return out;
}

// m^power for a symmetric positive semi-definite 2x2 (eigenvalues floored at `floor`).
Eigen::Matrix2d SymmetricPower(const Eigen::Matrix2d& m, double power, double floor) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(m);
  const Eigen::Vector2d values = eigen.eigenvalues().cwiseMax(floor).array().pow(power);
  return eigen.eigenvectors() * values.asDiagonal() * eigen.eigenvectors().transpose();
}

// The proxy's corners in the source camera and, transformed by T_i, in the base camera; false
// when a corner is behind either camera.
bool ProjectedCorners(const ComposedComponent& part, const Camera& camera, const Camera& base_camera,
                      std::vector<Vector2d>* from, std::vector<Vector2d>* to) {
  from->clear();
  to->clear();
  for (const Vector3d& corner : part.proxy.Corners()) {
    const Vector3d target = internal::TransformPoint(part, corner);
    if (camera.Depth(corner) <= 0.0 || base_camera.Depth(target) <= 0.0) return false;
    from->push_back(camera.Project(corner));
    to->push_back(base_camera.Project(target));
  }
  return true;
}
}  // namespace

namespace internal {

Vector2d Centroid(const std::vector<Vector2d>& points) {
  Vector2d sum = Vector2d::Zero();
  for (const Vector2d& p : points) sum += p;
  return points.empty() ? sum : Vector2d(sum / static_cast<double>(points.size()));
}

bool IntersectRayBox(const Vector3d& origin, const Vector3d& direction, const Cuboid& box,
                     Vector3d* hit) {
  double near = 0.0, far = std::numeric_limits<double>::infinity();
  const Vector3d lo = box.min_corner(), hi = box.max_corner();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(direction[k]) < 1e-15) {
      if (origin[k] < lo[k] || origin[k] > hi[k]) return false;
      continue;
    }
    double t0 = (lo[k] - origin[k]) / direction[k];
    double t1 = (hi[k] - origin[k]) / direction[k];
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0);
    far = std::min(far, t1);
    if (near > far) return false;
  }
  *hit = origin + near * direction;
  return true;
}

std::vector<Vector2d> ContactRegionPx(const Cuboid& region, const Camera& camera) {
  std::vector<Vector3d> samples = {region.center};
  for (const Vector3d& corner : region.Corners()) {
    samples.push_back(0.5 * (region.center + corner));
  }
  std::vector<Vector2d> points;
  for (const Vector3d& p : samples) {
    if (camera.Depth(p) > 0.0) points.push_back(camera.Project(p));
  }
  return points;
}

cv::Mat WarpMatrix(const Affine& affine) {
  // Pixel centres are at +0.5 (camera.h); OpenCV's warpAffine maps integer indices, so
  // conjugate by the half-pixel shift: i' = L i + (L (0.5, 0.5) + t - (0.5, 0.5)).
  cv::Mat m(2, 3, CV_64F);
  for (int r = 0; r < 2; ++r) {
    for (int k = 0; k < 3; ++k) m.at<double>(r, k) = affine(r, k);
  }
  const Vector2d shift = affine.leftCols<2>() * Vector2d(0.5, 0.5) - Vector2d(0.5, 0.5);
  m.at<double>(0, 2) += shift.x();
  m.at<double>(1, 2) += shift.y();
  return m;
}

cv::Rect WarpedBounds(const Affine& affine, const Vector2d& lo, const Vector2d& hi, int width,
                      int height) {
  Vector2d a = ApplyAffine(affine, lo), b = a;
  for (const Vector2d& corner : {Vector2d(hi.x(), lo.y()), Vector2d(lo.x(), hi.y()), hi}) {
    const Vector2d p = ApplyAffine(affine, corner);
    a = a.cwiseMin(p);
    b = b.cwiseMax(p);
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(a.x())) - 2);
  const int y0 = std::max(0, static_cast<int>(std::floor(a.y())) - 2);
  const int x1 = std::min(width, static_cast<int>(std::ceil(b.x())) + 2);
  const int y1 = std::min(height, static_cast<int>(std::ceil(b.y())) + 2);
  return x1 > x0 && y1 > y0 ? cv::Rect(x0, y0, x1 - x0, y1 - y0) : cv::Rect();
}

void WarpInto(const cv::Mat& source, const cv::Mat& m, const cv::Rect& roi, cv::Mat* dst) {
  if (roi.area() == 0) return;
  cv::Mat shifted = m.clone();
  shifted.at<double>(0, 2) -= roi.x;
  shifted.at<double>(1, 2) -= roi.y;
  cv::Mat view = (*dst)(roi);
  cv::warpAffine(source, view, shifted, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                 cv::Scalar::all(0));
}

}  // namespace internal

Affine FitAffine(const std::vector<Vector2d>& from, const std::vector<Vector2d>& to,
                 const std::vector<double>& weights, double similarity_spread_px) {
  Affine affine = Affine::Identity();
  const int n = static_cast<int>(std::min(from.size(), to.size()));
  if (n == 0) return affine;
  auto weight = [&](int r) { return r < static_cast<int>(weights.size()) ? weights[r] : 1.0; };
  Vector2d cf = Vector2d::Zero(), ct = Vector2d::Zero();
  double total = 0.0;
  for (int r = 0; r < n; ++r) {
    cf += weight(r) * from[r];
    ct += weight(r) * to[r];
    total += weight(r);
  }
  if (!(total > 0.0)) return affine;
  cf /= total;
  ct /= total;
  // Centred and weighted: W F X = W G in the least-squares sense, the linear part L = X^T.
  Eigen::MatrixXd f(n, 2), g(n, 2);
  for (int r = 0; r < n; ++r) {
    const double w = std::sqrt(weight(r));
    f.row(r) = w * (from[r] - cf).transpose();
    g.row(r) = w * (to[r] - ct).transpose();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(f, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd singular = svd.singularValues();
  if (n < 3 || singular(1) < 1e-9 * std::max(1.0, singular(0))) {
    affine.col(2) = ct - cf;  // degenerate: the translation between the centroids
    return affine;
  }
  Eigen::Matrix2d linear = svd.solve(g).transpose();
  if (similarity_spread_px > 0.0) {
    // The least-squares similarity (Umeyama in 2D): L_s = scale * rotation.
    const Eigen::Matrix2d cross = g.transpose() * f;  // sum w (to - ct)(from - cf)^T
    const double a = cross(0, 0) + cross(1, 1), b = cross(1, 0) - cross(0, 1);
    const double spread = f.squaredNorm();
    Eigen::Matrix2d similarity;
    similarity << a, -b, b, a;
    similarity /= std::max(spread, 1e-12);
    // Tikhonov towards it: min sum w |L f - g|^2 + lambda |L - L_s|^2, lambda = total weight
    // * similarity_spread_px^2: directions along which the points spread less than that
    // keep the similarity's scale instead of a collapsed (or flipped) one.
    const double lambda = total * similarity_spread_px * similarity_spread_px;
    linear = (g.transpose() * f + lambda * similarity) *
             (f.transpose() * f + lambda * Eigen::Matrix2d::Identity()).inverse();
  }
  affine.leftCols<2>() = linear;
  affine.col(2) = ct - linear * cf;
  return affine;
}

bool FitMomentAffine(const std::vector<Vector2d>& from, const std::vector<Vector2d>& to,
                     Affine* affine, const Vector2d* up_from, const Vector2d* up_to) {
  const size_t n = std::min(from.size(), to.size());
  if (n < 3) return false;
  const AreaMoments mf = PolygonMoments(ConvexHull(from)), mt = PolygonMoments(ConvexHull(to));
  if (!(mf.area >= 1.0 && mt.area >= 1.0)) return false;
  // Whitened, both outlines are unit discs; the points' correspondence picks the orthogonal
  // map between them (Procrustes: the polar factor of the whitened cross-covariance). A
  // reflection is kept: a plate turned past 90 degrees shows its other face, mirrored.
  const Vector2d cf = internal::Centroid(from), ct = internal::Centroid(to);
  Eigen::Matrix2d cross = Eigen::Matrix2d::Zero();
  for (size_t k = 0; k < n; ++k) cross += (to[k] - ct) * (from[k] - cf).transpose();
  constexpr double kFloorPx2 = 1e-6;  // a degenerate direction of an outline of >= 1 px^2
  const Eigen::Matrix2d from_whiten = SymmetricPower(mf.covariance, -0.5, kFloorPx2);
  const Eigen::Matrix2d whitened = SymmetricPower(mt.covariance, -0.5, kFloorPx2) * cross * from_whiten;
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(whitened, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix2d orthogonal = svd.matrixU() * svd.matrixV().transpose();
  if (up_from != nullptr && up_to != nullptr) {
    // An upright part: the 8 corners turn in 3D, no linear map of the image takes them all
    // where they go, and their compromise tilts the part; its vertical axis is one direction
    // in each image. The rotation taking it onto the base's, reflected about it when the
    // corners' map is a reflection.
    const Vector2d a = from_whiten * *up_from;
    const Vector2d b = SymmetricPower(mt.covariance, -0.5, kFloorPx2) * *up_to;
    // In whitened units (the outline's spread is 1 along every direction): an axis seen
    // nearly end-on (from above) says little of the turn; the corners decide then.
    if (a.norm() > kMinWhitenedUpLength && b.norm() > kMinWhitenedUpLength) {
      const Vector2d u = a.normalized(), w = b.normalized();
      const double c = u.dot(w), sine = u.x() * w.y() - u.y() * w.x();
      Eigen::Matrix2d rotation;
      rotation << c, -sine, sine, c;
      if (orthogonal.determinant() < 0.0) {
        rotation = (2.0 * w * w.transpose() - Eigen::Matrix2d::Identity()) * rotation;
      }
      orthogonal = rotation;
    }
  }
  const Eigen::Matrix2d linear = SymmetricPower(mt.covariance, 0.5, kFloorPx2) * orthogonal * from_whiten;
  if (!linear.allFinite()) return false;
  affine->leftCols<2>() = linear;
  affine->col(2) = mt.centroid - linear * mf.centroid;
  return true;
}

void WarpComponents(const ComposeOptions& options, Composition* composition) {
  const Camera& base_camera = composition->base_camera;
  const int width = base_camera.width, height = base_camera.height;
  for (ComposedComponent& part : composition->components) {
    const ImageObject& object = composition->sources[part.source]->object;
    const Component& component = SourceComponent(*composition, part);
    part.reference_points_px.clear();
    part.reference_points_3d.clear();
    part.target_points_px.clear();
    if (options.direct) {
      part.affine = DirectAffine(*composition, part, &composition->warnings);
    } else {
      const Camera& camera = *object.camera;
      const Vector3d eye = camera.camera_center_in_world();
      for (const Vector2d& a : SampleBoundary(component.silhouette, options.reference_points)) {
        Vector3d hit;
        if (!internal::IntersectRayBox(eye, camera.RayDirectionInWorld(a), part.proxy, &hit)) {
          continue;  // outside the proxy's projected silhouette
        }
        const Vector3d target = internal::TransformPoint(part, hit);
        if (base_camera.Depth(target) <= 0.0) continue;
        part.reference_points_px.push_back(a);
        part.reference_points_3d.push_back(hit);
        part.target_points_px.push_back(base_camera.Project(target));
      }
      if (static_cast<int>(part.reference_points_px.size()) < kMinReferencePoints) {
        composition->warnings.push_back(part.name + ": only " +
                                        std::to_string(part.reference_points_px.size()) +
                                        " reference points on its proxy; its corners added");
        for (const Vector3d& corner : part.proxy.Corners()) {
          const Vector3d target = internal::TransformPoint(part, corner);
          if (camera.Depth(corner) <= 0.0 || base_camera.Depth(target) <= 0.0) continue;
          part.reference_points_px.push_back(camera.Project(corner));
          part.reference_points_3d.push_back(corner);
          part.target_points_px.push_back(base_camera.Project(target));
        }
      }
      std::vector<Vector2d> corners_from, corners_to;
      const bool corners_seen = ProjectedCorners(part, camera, base_camera, &corners_from, &corners_to);
      // An upright part (at least half as tall as its narrower side: a leg, a pole, a back, a
      // robot's head) keeps its vertical axis; a flat one (a seat, a wing, a lid), whose axis
      // is short in the image and says little of its turn, follows its corners. A part round
      // about the vertical (a lamp's flat base disc, a cup's lid: a cylinder_z or an ellipsoid
      // with a round cross-section) keeps it too, however flat: turning it about z changes
      // nothing of it, so its corners' turn is no turn of its image. Its axis is measured over
      // the larger of its height and width: only its direction in each image matters, which a
      // round part shows unless it is seen straight down its axis (the whitened-length check of
      // FitMomentAffine then still hands it to the corners).
      const Cuboid& box = part.proxy;
      const bool round_section = std::max(box.size.x(), box.size.y()) <=
                                 kRoundSectionRatio * std::min(box.size.x(), box.size.y());
      const bool round_about_z =
          round_section && (part.shape == ProxyShape::kCylinderZ || part.shape == ProxyShape::kEllipsoid);
      const bool upright = round_about_z ||
                           box.size.z() >= kUprightHeightRatio * std::min(box.size.x(), box.size.y());
      const Vector3d half_up(0.0, 0.0, 0.5 * (round_about_z ? box.size.maxCoeff() : box.size.z()));
      const Vector2d up_from = camera.Project(box.center + half_up) - camera.Project(box.center - half_up);
      const Vector2d up_to = base_camera.Project(internal::TransformPoint(part, box.center + half_up)) -
                             base_camera.Project(internal::TransformPoint(part, box.center - half_up));
      if (options.warp == WarpModel::kMoments && corners_seen &&
          FitMomentAffine(corners_from, corners_to, &part.affine, upright ? &up_from : nullptr,
                          upright ? &up_to : nullptr)) {
        // A_i from the outlines (compose.h, WarpModel); the reference points and targets above
        // stay what the workbench shows: where the proxy carries the boundary.
      } else {
        // The paper's least squares. The proxy's corners join the boundary points: these lie
        // on the edges that outline the proxy in ITS camera; seen from the base camera other
        // edges outline it and those points fall inside the target outline. The eight corners,
        // projected by each camera, carry the whole box's change of view; together they weigh
        // corner_weight times the boundary points.
        std::vector<Vector2d> from = part.reference_points_px, to = part.target_points_px;
        std::vector<double> weights(from.size(), 1.0);
        const double corner_weight = options.corner_weight * std::max<size_t>(from.size(), 1) / 8.0;
        for (const Vector3d& corner : part.proxy.Corners()) {
          const Vector3d target = internal::TransformPoint(part, corner);
          if (camera.Depth(corner) <= 0.0 || base_camera.Depth(target) <= 0.0) continue;
          from.push_back(camera.Project(corner));
          to.push_back(base_camera.Project(target));
          weights.push_back(corner_weight);
        }
        part.affine = FitAffine(from, to, weights, options.similarity_spread_px);
      }
    }
    // The 2D contact points the BFS matches (compose.h, Slot): view-aware the contact
    // region's samples seen by the source camera, direct the contact edge's samples.
    const Camera& source_camera = *object.camera;
    for (Slot& slot : part.slots) {
      slot.warped_contact_points_px.clear();
      const std::vector<Vector2d> points =
          options.direct ? slot.contact_points_px
                         : internal::ContactRegionPx(slot.contact_region, source_camera);
      for (const Vector2d& p : points) {
        slot.warped_contact_points_px.push_back(internal::ApplyAffine(part.affine, p));
      }
    }
    const cv::Mat m = internal::WarpMatrix(part.affine);
    part.warped_mask = Image(width, height, 1);
    cv::Mat out = internal::MatView(part.warped_mask);
    const Box2d bounds = BoundsOf(component.silhouette);
    const cv::Rect roi = internal::WarpedBounds(part.affine, bounds.lo, bounds.hi, width, height);
    internal::WarpInto(internal::MatView(component.mask), m, roi, &out);
    if (roi.area() > 0) {
      cv::Mat view = out(roi);
      cv::threshold(view, view, 127, 255, cv::THRESH_BINARY);
    }
    part.warped_texture = Image();
  }
}

}  // namespace viewaware
