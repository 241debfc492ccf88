// The features of §4.1: viewpoint clusters, key points, C_l, N_l, D_l.
#include <doctest/doctest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "test_util.h"
#include "viewaware/synthesis.h"

namespace viewaware {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;

VectorXd Point(std::initializer_list<double> values) {
  VectorXd v(values.size());
  int i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

TEST_CASE("the default feature options are valid") {
  std::string why;
  CHECK(FeatureOptions().IsValid(&why));
  FeatureOptions options;
  options.key_points = 8;
  CHECK_FALSE(options.IsValid(&why));
  CHECK(why == "FeatureOptions: key_points must be in 4..6 (§4.1)");
}

TEST_CASE("mean shift with a flat kernel finds the clusters of known points") {
  // Three points near (0, 0), two near (1, 1), one alone at (0, 1).
  const std::vector<VectorXd> points = {Point({0.0, 0.0}), Point({1.0, 1.02}), Point({0.05, 0.0}),
                                        Point({0.0, 1.0}), Point({0.02, 0.04}), Point({1.03, 1.0})};
  int clusters = 0;
  const std::vector<int> labels = MeanShiftClusters(points, 0.2, {0.0, 0.0}, &clusters);
  CHECK(clusters == 3);
  // Numbered by decreasing size.
  CHECK(labels == std::vector<int>{0, 1, 0, 2, 0, 1});
  // A radius covering everything: one cluster.
  CHECK(MeanShiftClusters(points, 5.0, {}, &clusters) == std::vector<int>(6, 0));
  CHECK(clusters == 1);
}

TEST_CASE("mean shift wraps periodic coordinates") {
  // 0.95 and -0.95 are 0.1 apart on a circle of period 2; 0 is far from both.
  const std::vector<VectorXd> points = {Point({0.95}), Point({0.0}), Point({-0.95}), Point({0.98})};
  int clusters = 0;
  CHECK(MeanShiftClusters(points, 0.2, {2.0}, &clusters) == std::vector<int>{0, 1, 0, 0});
  CHECK(clusters == 2);
  // Without the period the two ends are 1.9 apart.
  CHECK(MeanShiftClusters(points, 0.2, {0.0}, &clusters) == std::vector<int>{0, 1, 2, 0});
  CHECK(clusters == 3);
}

TEST_CASE("camera parameters are normalised scale-free with wrapped angles") {
  Camera a, b, c;
  a.focal = 800.0, b.focal = 1000.0, c.focal = 1250.0;
  a.euler_zyx = Vector3d(M_PI - 0.05, 0.1, 0.0);
  b.euler_zyx = Vector3d(-M_PI + 0.05, 0.1, 0.0);
  c.euler_zyx = Vector3d(0.0, 0.1, 0.0);
  a.translation = Vector3d(0.0, 0.0, 5.0);
  b.translation = Vector3d(0.0, 0.0, 10.0);
  c.translation = Vector3d(0.0, 3.0, 4.0);
  const std::vector<VectorXd> p = NormalizedCameraParameters({a, b, c});
  REQUIRE(p.size() == 3);
  CHECK(p[0][0] == doctest::Approx(std::log(0.8)));  // ln(f / median f), median 1000
  CHECK(p[1][0] == doctest::Approx(0.0));
  CHECK(p[0][1] == doctest::Approx(1.0 - 0.05 / M_PI));  // angles / pi
  CHECK(p[1][1] == doctest::Approx(-1.0 + 0.05 / M_PI));
  CHECK(p[0][2] == doctest::Approx(0.1 / M_PI));
  CHECK(p[2][5] == doctest::Approx(3.0 / 5.0));  // t / |t|: only its direction
  CHECK(p[2][6] == doctest::Approx(4.0 / 5.0));
  // a and b look from the same direction, b from twice as far (or in a world unit half the
  // size): the same translation part.
  CHECK((p[0].tail<3>() - p[1].tail<3>()).norm() < 1e-12);
  // a and b differ by 0.1 rad in azimuth across the +-pi seam: one cluster when the rest agrees.
  b.focal = a.focal;
  b.translation = a.translation;
  int clusters = 0;
  const std::vector<int> labels = MeanShiftClusters(NormalizedCameraParameters({a, b, c}), 0.2, CameraParameterPeriods(), &clusters);
  CHECK(labels[0] == labels[1]);
  CHECK(labels[2] != labels[0]);
}

TEST_CASE("silhouette key points are the extreme boundary in fixed directions, in a fixed order") {
  // Each: the centroid of the boundary within 5 % of the extent of the extreme. At a corner
  // of the diamond (extent 4, band 0.2) the two clipped edges meet: (3.9, 2) for +x.
  const Polygon2d diamond = {Vector2d(2, 0), Vector2d(4, 2), Vector2d(2, 4), Vector2d(0, 2)};
  const std::vector<Vector2d> keys = SilhouetteKeyPoints(diamond, 4);
  REQUIRE(keys.size() == 4);
  CHECK((keys[0] - Vector2d(3.9, 2)).norm() < 1e-12);  // +x
  CHECK((keys[1] - Vector2d(2, 3.9)).norm() < 1e-12);  // +y (down in the image)
  CHECK((keys[2] - Vector2d(0.1, 2)).norm() < 1e-12);  // -x
  CHECK((keys[3] - Vector2d(2, 0.1)).norm() < 1e-12);  // -y
  // The same for another start vertex and the other orientation.
  const Polygon2d reversed = {Vector2d(0, 2), Vector2d(2, 4), Vector2d(4, 2), Vector2d(2, 0)};
  const std::vector<Vector2d> again = SilhouetteKeyPoints(reversed, 4);
  for (int i = 0; i < 4; ++i) CHECK((again[i] - keys[i]).norm() < 1e-12);
  // An edge facing a direction gives its midpoint, whatever its vertices (pulled in by the
  // 0.1 of the neighbouring edges inside the band: x = (2 * 2 + 0.2 * 1.95) / 2.2).
  const Polygon2d square = {Vector2d(0, 0), Vector2d(2, 0), Vector2d(2, 1.5), Vector2d(2, 2), Vector2d(0, 2)};
  CHECK((SilhouetteKeyPoints(square, 4)[0] - Vector2d(4.39 / 2.2, 1)).norm() < 1e-12);
  // An edge that nearly faces it (a square turned by half a degree) still gives a point
  // near its midpoint, not whichever corner sticks out: the extreme vertex jumped between
  // the two ends of the edge as the tilt changed sign.
  for (const double degrees : {0.5, -0.5}) {
    const double a = degrees * M_PI / 180.0;
    const Eigen::Rotation2Dd turn(a);
    Polygon2d turned;
    for (const Vector2d& p : {Vector2d(-1, -1), Vector2d(1, -1), Vector2d(1, 1), Vector2d(-1, 1)}) turned.push_back(turn * p);
    const Vector2d right = SilhouetteKeyPoints(turned, 4)[0];
    CAPTURE(degrees);
    CHECK(std::abs(right.y()) < 0.1);  // the corners are at y = -+1
  }
}

Component Part(const std::string& type, int instance, Vector2d at, Vector3d size) {
  Component c;
  c.type = type;
  c.instance = instance;
  c.silhouette = {at, at + Vector2d(10, 0), at + Vector2d(10, 20), at + Vector2d(0, 20)};
  c.proxy = Cuboid{Vector3d::Zero(), size};
  return c;
}

ImageObject Stool(const std::string& path, int legs, double azimuth) {
  ImageObject o;
  o.source_path = path;
  o.category = "stool";
  Camera camera;
  camera.focal = 800.0;
  camera.euler_zyx = Vector3d(azimuth, 0.3, 0.0);
  camera.translation = Vector3d(0.0, 0.0, 6.0);
  o.camera = camera;
  o.components.push_back(Part("seat", 1, Vector2d(0, 0), Vector3d(1.0, 1.0, 0.1)));
  for (int i = 0; i < legs; ++i) {
    o.components.push_back(Part("leg", i + 1, Vector2d(10.0 * i, 20), Vector3d(0.1, 0.1, 0.4 + 0.2 * i)));
    o.edges.push_back(ContactEdge{0, i + 1, {}, 10});
  }
  return o;
}

CategorySpec StoolSpec() {
  CategorySpec spec;
  spec.name = "stool";
  spec.base_type = "seat";
  spec.types = {{"seat", 1, false, {}}, {"leg", 0, true, {}}, {"back", 1, false, {}}};
  return spec;
}

TEST_CASE("features of hand-made objects: V, N_l, C_l (instances averaged) and D_l") {
  const std::vector<ImageObject> objects = {Stool("a.json", 3, 0.5), Stool("b.json", 2, 0.52),
                                            Stool("c.json", 3, -1.5)};
  FeatureOptions options;
  options.key_points = 4;
  options.pdm_components = 1;
  const TrainingSet data = ExtractFeatures(options, StoolSpec(), objects);
  std::string why;
  REQUIRE_MESSAGE(data.IsValid(&why), why);
  CHECK(data.types == std::vector<std::string>{"seat", "leg", "back"});
  CHECK(data.viewpoints == 2);  // azimuths 0.5, 0.52 together; -1.5 alone
  CHECK(data.observations[0].viewpoint == 0);
  CHECK(data.observations[1].viewpoint == 0);
  CHECK(data.observations[2].viewpoint == 1);
  const TypeObservation& legs = data.observations[0].types[1];
  CHECK(legs.count == 3);
  REQUIRE(legs.geometry.size() == 3 + 2 * 1);
  // The mean size of the three legs (heights 0.4, 0.6, 0.8).
  CHECK(legs.geometry[2] == doctest::Approx(0.6));
  CHECK(std::isnan(legs.geometry[4]));  // the other cluster's PDM block is missing
  CHECK_FALSE(std::isnan(legs.geometry[3]));
  CHECK(std::isnan(data.observations[2].types[1].geometry[3]));
  // D: the seat touches 3 legs; each leg touches the seat; legs do not touch each other.
  CHECK(data.observations[0].types[0].adjacency == std::vector<int>{0, 3, 0});
  CHECK(legs.adjacency == std::vector<int>{1, 0, 0});
  CHECK(data.observations[1].types[0].adjacency == std::vector<int>{0, 2, 0});
  // No back anywhere.
  CHECK(data.observations[0].types[2].count == 0);
  CHECK(data.observations[0].types[2].geometry.size() == 0);
}

TEST_CASE("objects without a camera or of another category are refused by name") {
  std::vector<ImageObject> objects = {Stool("a.json", 3, 0.5), Stool("b.json", 2, 0.5)};
  objects[1].camera.reset();
  CHECK(testing::InputErrorMessage([&] { ExtractFeatures(FeatureOptions(), StoolSpec(), objects); }) ==
        "b.json: camera: not calibrated");
  objects[1] = Stool("b.json", 2, 0.5);
  objects[1].category = "chair";
  CHECK(testing::InputErrorMessage([&] { ExtractFeatures(FeatureOptions(), StoolSpec(), objects); }) ==
        "b.json: category: 'chair', the training set's is 'stool'");
  objects[1] = Stool("b.json", 2, 0.5);
  objects[1].components[1].proxy.reset();
  CHECK(testing::InputErrorMessage([&] { ExtractFeatures(FeatureOptions(), StoolSpec(), objects); }) ==
        "b.json: leg#1: no proxy fitted");
}

}  // namespace
}  // namespace viewaware
