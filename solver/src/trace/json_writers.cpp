#include "viewaware/json_writers.h"

#include <cmath>

namespace viewaware {
namespace {

using ojson = nlohmann::ordered_json;

ojson Number(double value) { return std::isfinite(value) ? ojson(value) : ojson(nullptr); }

ojson Vector(const Eigen::Vector3d& v) { return {Number(v.x()), Number(v.y()), Number(v.z())}; }

template <size_t N>
ojson Array(const std::array<double, N>& values) {
  ojson out = ojson::array();
  for (double value : values) out.push_back(Number(value));
  return out;
}

}  // namespace

ojson CameraToJson(const Camera& camera) {
  ojson out = {{"focal", Number(camera.focal)},
               {"euler_zyx", Vector(camera.euler_zyx)},
               {"translation", Vector(camera.translation)},
               {"width", camera.width},
               {"height", camera.height}};
  if (camera.HasDistortion()) out["distortion"] = Array(camera.distortion);  // k1 k2 p1 p2 k3
  return out;
}

ojson SolveSummaryToJson(const SolveSummary& summary) {
  return {{"termination", ToString(summary.termination)},
          {"message", summary.message},
          {"iterations", summary.iterations},
          {"initial_cost", Number(summary.initial_cost)},
          {"final_cost", Number(summary.final_cost)},
          {"time_s", Number(summary.time_s)}};
}

ojson CalibrationSummaryToJson(const CalibrationSummary& summary) {
  const CalibrationResiduals& r = summary.residuals;
  ojson out;
  out["camera"] = CameraToJson(summary.camera);
  out["focal_source"] = ToString(summary.focal_source);
  out["focal_determined"] = summary.focal_determined;
  out["focal_sigma"] = Number(summary.focal_sigma);
  out["focal_interval_68"] = Array(summary.focal_interval_68);
  out["distortion_corrected"] = summary.distortion_corrected;
  out["min_singular_value"] = Number(summary.min_singular_value);
  out["min_singular_value_no_prior"] = Number(summary.min_singular_value_no_prior);
  out["residuals"] = {{"a1_equations", Array(r.a1_equations)},
                      {"a1_relative", Array(r.a1_relative)},
                      {"origin_px", Number(r.origin_px)},
                      {"up_px", Number(r.up_px)},
                      {"axis_px", Array(r.axis_px)},
                      {"line_rms_px", Array(r.line_rms_px)},
                      {"circle_rms_px", Array(r.circle_rms_px)},
                      {"rms_px", Number(r.rms_px)}};
  out["summary"] = SolveSummaryToJson(summary.solve);
  out["warnings"] = summary.warnings;
  return out;
}

}  // namespace viewaware
