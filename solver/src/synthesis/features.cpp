// The features of §4.1: viewpoint clusters (mean shift on the calibrated cameras), the
// geometry vectors C_l (proxy size + PDM weights of silhouette key points, per viewpoint
// cluster), instance counts N_l and adjacency counts D_l.
//
// Where the paper is silent:
// - "Normalised" camera parameters: we make one radius meaningful for all seven by scale-free
//   units: angles / pi (wrapped, period 2), ln(f / median f), t / |t|. A radius of 0.2
//   is then 36 degrees, about 20 % of the focal length, or 0.2 rad of the direction of t.
//   Min-max or z-score normalisation would blow a parameter that barely varies (the roll of
//   upright photos) up to the full range and split clusters on its noise. t keeps only its
//   direction (where the object sits in the frame): each image's world unit is its own (its
//   up point), so |t| is not comparable between images, and it is how far the camera had to
//   stand to frame the object, not where it looks from. With t / median |t| (generator
//   version 3's demo), the tall floor lamps' distant cameras made viewpoint clusters of their
//   own: V then stood for the family, and P(S_l | R, V) needed R once per such cluster.
// - The "4-6 consistently labelled key points": the paper labels them by hand; we take, along
//   `count` fixed image directions, the centroid of the silhouette's boundary within 5 % of
//   its extent of the extreme in that direction. They are consistent across images of one
//   type without labelling, independent of the polygon's start vertex, orientation and
//   vertex density. The extreme vertex itself (generator version 3's features) jumps between
//   the two ends of an edge that nearly faces the direction (a pole's, a leg's, a wing's
//   edges) with a degree of tilt: within one style its PDM weights were bimodal, and BIC
//   split styles on that.
// - PDM shapes are the key points centred and scaled to unit RMS radius (the size is in the
//   proxy part of C_l); no rotation alignment, as the in-image rotation is what the
//   viewpoint changes. Principal axes: the top pdm_components eigenvectors of the cluster's
//   shape covariance, sign fixed so the largest entry is positive; a cluster with fewer
//   shapes than components gets zero columns (the dimension stays fixed).
// - The PDM blocks of the other viewpoint clusters are missing (NaN), not zero as "arranged
//   by cluster index" might read: zeros would be constants that every style's Gaussian fits
//   with a vanishing variance, and their densities would swamp the likelihood (and BIC) as
//   the clusters multiply. The diagonal Gaussian marginalises missing entries out exactly.
// - Several instances of one type (legs, arms): C_l is the mean of their proxy sizes and of
//   their normalised key points, so C_l keeps one dimension whatever N_l; N_l carries the
//   count. D_l[j] counts the distinct type-j components touching any instance of l (for
//   j = l: instances touching another instance).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <Eigen/Eigenvalues>

#include "viewaware/errors.h"
#include "viewaware/synthesis.h"

namespace viewaware {

namespace {
constexpr double kKeyPointBand = 0.05;  // of the silhouette's extent along the direction
}  // namespace

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// a - b, wrapped into [-period/2, period/2) when the period is > 0.
VectorXd WrappedDifference(const VectorXd& a, const VectorXd& b, const std::vector<double>& periods) {
  VectorXd d = a - b;
  for (int i = 0; i < d.size(); ++i) {
    const double period = i < static_cast<int>(periods.size()) ? periods[i] : 0.0;
    if (period > 0.0) d[i] -= period * std::floor(d[i] / period + 0.5);
  }
  return d;
}

}  // namespace

bool FeatureOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* text) {
    if (why) *why = std::string("FeatureOptions: ") + text;
    return false;
  };
  if (!(viewpoint_radius > 0.0)) return fail("viewpoint_radius must be > 0");
  if (key_points < 4 || key_points > 6) return fail("key_points must be in 4..6 (§4.1)");
  if (pdm_components < 1) return fail("pdm_components must be at least 1");
  return true;
}

std::vector<double> CameraParameterPeriods() { return {0.0, 2.0, 2.0, 2.0, 0.0, 0.0, 0.0}; }

std::vector<VectorXd> NormalizedCameraParameters(const std::vector<Camera>& cameras) {
  if (cameras.empty()) return {};
  std::vector<double> focals;
  for (const Camera& c : cameras) focals.push_back(c.focal);
  const double focal = Median(focals);
  std::vector<VectorXd> points;
  for (const Camera& c : cameras) {
    VectorXd p(7);
    p << std::log(c.focal / focal), c.euler_zyx / M_PI, c.translation / std::max(c.translation.norm(), 1e-12);
    p.segment<3>(1) = WrappedDifference(p.segment<3>(1), VectorXd::Zero(3), {2.0, 2.0, 2.0});
    points.push_back(p);
  }
  return points;
}

std::vector<int> MeanShiftClusters(const std::vector<VectorXd>& points, double radius,
                                   const std::vector<double>& periods, int* clusters) {
  const int n = static_cast<int>(points.size());
  std::vector<VectorXd> modes;
  std::vector<int> label(n, -1);
  for (int i = 0; i < n; ++i) {
    VectorXd x = points[i];
    for (int iteration = 0; iteration < 200; ++iteration) {
      VectorXd shift = VectorXd::Zero(x.size());
      int inside = 0;
      for (const VectorXd& p : points) {
        const VectorXd d = WrappedDifference(p, x, periods);
        if (d.norm() <= radius) shift += d, ++inside;
      }
      shift /= std::max(inside, 1);
      x += shift;
      if (shift.norm() < 1e-6 * radius) break;
    }
    for (size_t m = 0; m < modes.size() && label[i] < 0; ++m) {
      if (WrappedDifference(x, modes[m], periods).norm() < 0.5 * radius) label[i] = static_cast<int>(m);
    }
    if (label[i] < 0) {
      label[i] = static_cast<int>(modes.size());
      modes.push_back(x);
    }
  }
  // Renumber by decreasing size; modes are already in order of their first point.
  const int count = static_cast<int>(modes.size());
  std::vector<int> size(count, 0), order(count);
  for (int l : label) ++size[l];
  for (int m = 0; m < count; ++m) order[m] = m;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> rank(count);
  for (int m = 0; m < count; ++m) rank[order[m]] = m;
  for (int& l : label) l = rank[l];
  if (clusters) *clusters = count;
  return label;
}

std::vector<Eigen::Vector2d> SilhouetteKeyPoints(const Polygon2d& silhouette, int count) {
  std::vector<Eigen::Vector2d> keys;
  const size_t n = silhouette.size();
  for (int i = 0; i < count; ++i) {
    const double angle = 2.0 * M_PI * i / count;
    const Eigen::Vector2d direction(std::cos(angle), std::sin(angle));
    double best = -std::numeric_limits<double>::infinity(), least = -best;
    for (const Eigen::Vector2d& p : silhouette) {
      best = std::max(best, direction.dot(p));
      least = std::min(least, direction.dot(p));
    }
    // The centroid of the boundary that lies within kKeyPointBand of the extent of the
    // extreme (length-weighted, each edge clipped to that band).
    const double threshold = best - kKeyPointBand * (best - least);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double length = 0.0;
    for (size_t e = 0; e < n; ++e) {
      Eigen::Vector2d a = silhouette[e], b = silhouette[(e + 1) % n];
      double pa = direction.dot(a), pb = direction.dot(b);
      if (pa < threshold && pb < threshold) continue;
      if (pa < threshold) a += (b - a) * ((threshold - pa) / (pb - pa));
      if (pb < threshold) b += (a - b) * ((threshold - pb) / (pa - pb));
      const double l = (b - a).norm();
      sum += l * 0.5 * (a + b);
      length += l;
    }
    if (length > 0.0) {
      keys.push_back(sum / length);
      continue;
    }
    // Degenerate (a point, or one vertex): the mean of the extreme vertices.
    sum.setZero();
    int tied = 0;
    for (const Eigen::Vector2d& p : silhouette) {
      if (direction.dot(p) >= best - 1e-9 * (1.0 + std::abs(best))) sum += p, ++tied;
    }
    keys.push_back(sum / std::max(tied, 1));
  }
  return keys;
}

namespace {

// Key points centred and scaled to unit RMS radius, as x0 y0 x1 y1 ...
VectorXd NormalizedShape(const Polygon2d& silhouette, int count) {
  const std::vector<Eigen::Vector2d> keys = SilhouetteKeyPoints(silhouette, count);
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& k : keys) centre += k;
  centre /= count;
  VectorXd shape(2 * count);
  double sum = 0.0;
  for (int i = 0; i < count; ++i) {
    shape.segment<2>(2 * i) = keys[i] - centre;
    sum += (keys[i] - centre).squaredNorm();
  }
  const double rms = std::sqrt(sum / count);
  return rms > 0.0 ? VectorXd(shape / rms) : shape;
}

// The top `components` principal axes of the shapes (columns), sign-fixed; zero columns
// beyond the shapes' rank.
MatrixXd PrincipalAxes(const std::vector<VectorXd>& shapes, const VectorXd& mean, int components) {
  const int d = static_cast<int>(mean.size());
  MatrixXd covariance = MatrixXd::Zero(d, d);
  for (const VectorXd& s : shapes) covariance += (s - mean) * (s - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<MatrixXd> solver(covariance);
  MatrixXd axes = MatrixXd::Zero(d, components);
  const int usable = std::min<int>(components, static_cast<int>(shapes.size()) - 1);
  for (int c = 0; c < usable; ++c) {
    const int column = d - 1 - c;  // eigenvalues ascending
    if (!(solver.eigenvalues()[column] > 1e-12 * (1.0 + solver.eigenvalues()[d - 1]))) break;
    VectorXd axis = solver.eigenvectors().col(column);
    Eigen::Index largest;
    axis.cwiseAbs().maxCoeff(&largest);
    if (axis[largest] < 0.0) axis = -axis;
    axes.col(c) = axis;
  }
  return axes;
}

}  // namespace

TrainingSet ExtractFeatures(const FeatureOptions& options, const CategorySpec& spec,
                            const std::vector<ImageObject>& objects) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("FeatureOptions", "", why);
  TrainingSet data;
  data.category = spec.name;
  for (const ComponentType& type : spec.types) data.types.push_back(type.name);
  const int L = static_cast<int>(data.types.size());
  std::vector<Camera> cameras;
  for (const ImageObject& object : objects) {
    if (object.category != spec.name) {
      throw InputError(object.source_path, "category", "'" + object.category + "', the training set's is '" + spec.name + "'");
    }
    if (!object.camera) throw InputError(object.source_path, "camera", "not calibrated");
    for (const Component& c : object.components) {
      if (!c.proxy) throw InputError(object.source_path, c.name(), "no proxy fitted");
    }
    cameras.push_back(*object.camera);
  }
  int clusters = 0;
  const std::vector<int> viewpoint = MeanShiftClusters(NormalizedCameraParameters(cameras),
                                                       options.viewpoint_radius, CameraParameterPeriods(), &clusters);
  data.viewpoints = std::max(clusters, 1);

  const int K = static_cast<int>(objects.size());
  const int p = options.pdm_components;
  // Per object and type: the instances, their mean size and mean normalised shape.
  std::vector<std::vector<std::vector<int>>> instances(K, std::vector<std::vector<int>>(L));
  std::vector<std::vector<VectorXd>> shape(K, std::vector<VectorXd>(L));
  data.observations.resize(K);
  for (int k = 0; k < K; ++k) {
    const ImageObject& object = objects[k];
    Observation& o = data.observations[k];
    o.source = object.source_path;
    o.viewpoint = viewpoint[k];
    o.types.resize(L);
    for (size_t i = 0; i < object.components.size(); ++i) {
      for (int l = 0; l < L; ++l) {
        if (object.components[i].type == data.types[l]) instances[k][l].push_back(static_cast<int>(i));
      }
    }
    for (int l = 0; l < L; ++l) {
      TypeObservation& t = o.types[l];
      t.count = static_cast<int>(instances[k][l].size());
      t.adjacency.assign(L, 0);
      if (t.count == 0) continue;
      Eigen::Vector3d size = Eigen::Vector3d::Zero();
      shape[k][l] = VectorXd::Zero(2 * options.key_points);
      std::vector<std::set<int>> touching(L);
      for (int i : instances[k][l]) {
        size += object.components[i].proxy->size;
        shape[k][l] += NormalizedShape(object.components[i].silhouette, options.key_points);
        for (int n : object.Neighbours(i)) {
          for (int j = 0; j < L; ++j) {
            if (object.components[n].type == data.types[j]) touching[j].insert(n);
          }
        }
      }
      shape[k][l] /= t.count;
      for (int j = 0; j < L; ++j) t.adjacency[j] = static_cast<int>(touching[j].size());
      t.geometry = VectorXd::Constant(3 + data.viewpoints * p, std::numeric_limits<double>::quiet_NaN());
      t.geometry.head<3>() = size / t.count;
    }
  }
  // PDM per type and viewpoint cluster; the weights go to the cluster's block of C_l.
  for (int l = 0; l < L; ++l) {
    for (int v = 0; v < data.viewpoints; ++v) {
      std::vector<int> members;
      std::vector<VectorXd> shapes;
      for (int k = 0; k < K; ++k) {
        if (viewpoint[k] == v && data.observations[k].types[l].count > 0) members.push_back(k), shapes.push_back(shape[k][l]);
      }
      if (members.empty()) continue;
      VectorXd mean = VectorXd::Zero(shapes[0].size());
      for (const VectorXd& s : shapes) mean += s;
      mean /= static_cast<double>(shapes.size());
      const MatrixXd axes = PrincipalAxes(shapes, mean, p);  // zero columns: weights 0, not missing
      for (size_t m = 0; m < members.size(); ++m) {
        data.observations[members[m]].types[l].geometry.segment(3 + v * p, p) = axes.transpose() * (shapes[m] - mean);
      }
    }
  }
  return data;
}

}  // namespace viewaware
