// The author's OpenCV calibration of the real circle-grid photos (ximea_circle_grid,
// out_camera_data_left.xml: see ../shared/realdata/PROVENANCE.md), read without OpenCV: the
// intrinsics, distortion, per-view extrinsics and detected circle centres. Shared by the
// calibration's and the annotation assistance's real-photograph tests and reports.
#pragma once

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace viewaware::realdata {

struct GridCalibration {
  int width = 0, height = 0, board_width = 0, board_height = 0;
  double square = 0.0;
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  double dist[5] = {0, 0, 0, 0, 0};  // k1 k2 p1 p2 k3 (OpenCV order)
  std::vector<Eigen::Vector3d> rvecs, tvecs;
  std::vector<std::vector<Eigen::Vector2d>> image_points;  // per view, OpenCV pixel coords
};

// The text between <tag ...> and </tag>; for an opencv-matrix, the contents of <data>.
inline std::vector<double> XmlNumbers(const std::string& xml, const std::string& tag) {
  const size_t open = xml.find("<" + tag);
  if (open == std::string::npos) return {};
  const size_t close = xml.find("</" + tag + ">", open);
  std::string body = xml.substr(open, close - open);
  const size_t data = body.find("<data>");
  body = data != std::string::npos ? body.substr(data + 6) : body.substr(body.find('>') + 1);
  const size_t end = body.find("</data>");
  if (end != std::string::npos) body = body.substr(0, end);
  std::istringstream in(body);
  std::vector<double> values;
  double value;
  while (in >> value) values.push_back(value);
  return values;
}

inline bool LoadGridCalibration(const std::string& path, GridCalibration* out) {
  std::ifstream file(path);
  if (!file) return false;
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string xml = buffer.str();
  auto scalar = [&](const char* tag) {
    const std::vector<double> v = XmlNumbers(xml, tag);
    return v.empty() ? 0.0 : v[0];
  };
  out->width = static_cast<int>(scalar("image_width"));
  out->height = static_cast<int>(scalar("image_height"));
  out->board_width = static_cast<int>(scalar("board_width"));
  out->board_height = static_cast<int>(scalar("board_height"));
  out->square = scalar("square_size");
  const std::vector<double> k = XmlNumbers(xml, "camera_matrix_left");
  const std::vector<double> d = XmlNumbers(xml, "distortion_coefficients_left");
  const std::vector<double> e = XmlNumbers(xml, "extrinsic_parameters_left");
  const std::vector<double> p = XmlNumbers(xml, "image_points_left");
  const int n = out->board_width * out->board_height;
  if (k.size() != 9 || d.size() != 5 || e.size() % 6 != 0 || n <= 0) return false;
  const int views = static_cast<int>(e.size() / 6);
  if (static_cast<int>(p.size()) != views * n * 2) return false;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out->k(r, c) = k[3 * r + c];
  for (int i = 0; i < 5; ++i) out->dist[i] = d[i];
  for (int v = 0; v < views; ++v) {
    out->rvecs.emplace_back(e[6 * v], e[6 * v + 1], e[6 * v + 2]);
    out->tvecs.emplace_back(e[6 * v + 3], e[6 * v + 4], e[6 * v + 5]);
    std::vector<Eigen::Vector2d> points;
    for (int i = 0; i < n; ++i) points.emplace_back(p[2 * (v * n + i)], p[2 * (v * n + i) + 1]);
    out->image_points.push_back(points);
  }
  return true;
}

inline Eigen::Matrix3d Rodrigues(const Eigen::Vector3d& rvec) {
  const double angle = rvec.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rvec / angle).toRotationMatrix();
}

}  // namespace viewaware::realdata
