#include "viewaware/evaluation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "core/hexagon.h"
#include "proxies/proxy_internal.h"

#include "viewaware/calibration.h"
#include "viewaware/errors.h"
#include "viewaware/scene.h"

namespace viewaware {
namespace {

// The median of the finite, non-negative values; -1 (printed as "-") when there is none.
double MedianOfValid(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(),
                              [](double v) { return !(v >= 0.0) || !std::isfinite(v); }),
               values.end());
  return values.empty() ? -1.0 : viewaware::Median(std::move(values));
}

Polygon2d ProjectedHull(const Camera& camera, const Cuboid& cuboid) {
  Polygon2d corners;
  for (const auto& corner : cuboid.Corners()) {
    if (camera.Depth(corner) <= 0.0) return {};
    corners.push_back(camera.Project(corner));
  }
  return internal::ConvexHull(corners);
}

double Percent(double value, double height) {
  return value < 0.0 || height <= 0.0 ? -1.0 : 100.0 * value / height;
}

CuboidSetErrors SetErrors(const std::vector<double>& ious, const std::vector<double>& box_like_ious,
                          const std::vector<double>& centers, const StructureResiduals& structure,
                          double height) {
  CuboidSetErrors errors;
  errors.median_iou = MedianOfValid(ious);
  errors.median_iou_box_like = MedianOfValid(box_like_ious);
  errors.median_center_error_pct = MedianOfValid(centers);
  errors.on_pct = Percent(structure.on, height);
  errors.on_ground_pct = Percent(structure.on_ground, height);
  errors.symmetry_pct = Percent(structure.symmetry, height);
  return errors;
}

EvaluationMedians Summarise(const std::vector<const ImageEvaluation*>& images,
                            const std::string& category) {
  EvaluationMedians m;
  m.category = category;
  std::vector<double> focal, rotation, origin, up, true_box_iou;
  int inside_68 = 0, inside_2sigma = 0;
  std::vector<double> iou[2], box_like[2], center[2], on[2], ground[2], sym[2];
  for (const ImageEvaluation* image : images) {
    ++m.images;
    if (!image->ok) {
      ++m.failed;
      continue;
    }
    focal.push_back(image->focal_error_pct);
    inside_68 += image->focal_in_68 ? 1 : 0;
    inside_2sigma += image->focal_in_2sigma ? 1 : 0;
    rotation.push_back(image->rotation_error_deg);
    origin.push_back(image->origin_px);
    up.push_back(image->up_px);
    true_box_iou.push_back(image->true_box_iou);
    const CuboidSetErrors* sets[2] = {&image->initial, &image->fitted};
    for (int s = 0; s < 2; ++s) {
      iou[s].push_back(sets[s]->median_iou);
      box_like[s].push_back(sets[s]->median_iou_box_like);
      center[s].push_back(sets[s]->median_center_error_pct);
      on[s].push_back(sets[s]->on_pct);
      ground[s].push_back(sets[s]->on_ground_pct);
      sym[s].push_back(sets[s]->symmetry_pct);
    }
  }
  m.focal_error_pct = MedianOfValid(focal);
  if (!focal.empty()) {
    m.focal_coverage_68 = static_cast<double>(inside_68) / focal.size();
    m.focal_coverage_2sigma = static_cast<double>(inside_2sigma) / focal.size();
  }
  m.rotation_error_deg = MedianOfValid(rotation);
  m.origin_px = MedianOfValid(origin);
  m.up_px = MedianOfValid(up);
  m.true_box_iou = MedianOfValid(true_box_iou);
  CuboidSetErrors* sets[2] = {&m.initial, &m.fitted};
  for (int s = 0; s < 2; ++s) {
    sets[s]->median_iou = MedianOfValid(iou[s]);
    sets[s]->median_iou_box_like = MedianOfValid(box_like[s]);
    sets[s]->median_center_error_pct = MedianOfValid(center[s]);
    sets[s]->on_pct = MedianOfValid(on[s]);
    sets[s]->on_ground_pct = MedianOfValid(ground[s]);
    sets[s]->symmetry_pct = MedianOfValid(sym[s]);
  }
  return m;
}

}  // namespace

double ProjectedCuboidIoU(const Camera& camera, const Cuboid& cuboid, const Polygon2d& polygon) {
  return ConvexPolygonIoU(ProjectedHull(camera, cuboid), polygon);
}

StructureResiduals MeasureStructure(const CategorySpec& spec, const ImageObject& object,
                                    const std::vector<Cuboid>& cuboids) {
  StructureResiduals r;
  for (const UnaryConstraint& unary : spec.unary) {
    if (unary.constraint != ConstraintType::kOnGround) continue;
    for (int i : internal::ComponentsOfType(object, unary.type)) {
      r.on_ground = std::max(r.on_ground, std::abs(cuboids[i].min_corner().z()));
    }
  }
  for (const PairwiseConstraint& pair : spec.pairwise) {
    const auto as = internal::ComponentsOfType(object, pair.a);
    const auto bs = internal::ComponentsOfType(object, pair.b);
    if (pair.constraint == ConstraintType::kOn) {
      for (int i : as) {
        for (int j : bs) {
          if (i == j) continue;
          r.on =
              std::max(r.on, std::abs(cuboids[i].min_corner().z() - cuboids[j].max_corner().z()));
        }
      }
    } else if (pair.constraint == ConstraintType::kSymmetry) {
      const int axis = PlaneNormalAxis(pair.plane);
      for (int i : as) {
        double best = std::numeric_limits<double>::infinity();
        Eigen::Vector3d mirrored = cuboids[i].center;
        mirrored[axis] = -mirrored[axis];
        for (int j : bs) {
          if (j != i) best = std::min(best, (mirrored - cuboids[j].center).norm());
        }
        if (std::isfinite(best)) r.symmetry = std::max(r.symmetry, best);
      }
    }
  }
  return r;
}

ImageEvaluation EvaluateFittedObject(const Camera& camera, const DemoTruth& truth,
                                     const CategorySpec& spec, const ImageObject& object,
                                     const std::vector<Cuboid>& initial) {
  ImageEvaluation e;
  e.annotation = object.source_path;
  e.category = spec.name;
  const Camera& true_camera = truth.camera;
  e.focal_error_pct = 100.0 * std::abs(camera.focal - true_camera.focal) / true_camera.focal;
  e.rotation_error_deg =
      RotationErrorDegrees(camera.cam_from_world_rotation(), true_camera.cam_from_world_rotation());
  e.origin_px =
      (camera.Project(Eigen::Vector3d::Zero()) - true_camera.Project(Eigen::Vector3d::Zero()))
          .norm();
  e.up_px =
      (camera.Project(Eigen::Vector3d::UnitZ()) - true_camera.Project(Eigen::Vector3d::UnitZ()))
          .norm();
  for (const DemoPartTruth& part : truth.parts) {
    e.object_height = std::max(e.object_height, part.box.max_corner().z());
  }
  const int n = static_cast<int>(object.components.size());
  std::vector<Cuboid> fitted(n);
  std::vector<double> iou[2], box_like[2], center[2], true_iou;
  for (int i = 0; i < n; ++i) {
    const Component& component = object.components[i];
    fitted[i] = component.proxy.value_or(initial[i]);
    ComponentErrors c;
    c.component = internal::ComponentName(component);
    c.iou_initial = ProjectedCuboidIoU(camera, initial[i], component.silhouette);
    c.iou_fitted = ProjectedCuboidIoU(camera, fitted[i], component.silhouette);
    for (const DemoPartTruth& part : truth.parts) {
      if (part.component != component.type || part.instance != component.instance) continue;
      c.center_error_initial_pct =
          Percent((initial[i].center - part.box.center).norm(), e.object_height);
      c.center_error_fitted_pct =
          Percent((fitted[i].center - part.box.center).norm(), e.object_height);
      true_iou.push_back(ProjectedCuboidIoU(true_camera, part.box, component.silhouette));
      if (true_iou.back() >= kBoxLikeTrueIoU) {
        box_like[0].push_back(c.iou_initial);
        box_like[1].push_back(c.iou_fitted);
      }
    }
    iou[0].push_back(c.iou_initial);
    iou[1].push_back(c.iou_fitted);
    center[0].push_back(c.center_error_initial_pct);
    center[1].push_back(c.center_error_fitted_pct);
    e.components.push_back(c);
  }
  e.true_box_iou = MedianOfValid(true_iou);
  e.initial = SetErrors(iou[0], box_like[0], center[0], MeasureStructure(spec, object, initial),
                        e.object_height);
  e.fitted = SetErrors(iou[1], box_like[1], center[1], MeasureStructure(spec, object, fitted),
                       e.object_height);
  e.ok = true;
  return e;
}

ImageEvaluation EvaluateAnnotation(const std::string& annotation_path,
                                   const std::string& truth_path,
                                   const EvaluationOptions& options) {
  ImageEvaluation failed;
  failed.annotation = annotation_path;
  try {
    const CategorySpec spec = ResolveCategory(annotation_path, options.category);
    failed.category = spec.name;
    const DemoTruth truth = ReadDemoTruth(truth_path);
    ImageObject object =
        LoadImageObject(annotation_path, spec, SceneOptions::GeometryOnly(), nullptr);
    CalibrationOptions calibration;
    calibration.source = annotation_path;
    calibration.focal_prior = options.focal_prior;
    calibration.hold_focal = options.hold_focal && options.focal_prior > 0.0;
    calibration.distortion = options.distortion;
    CalibrationSummary calibrated;
    if (!Calibrate(calibration, CalibrationInputOf(object), &calibrated)) {
      failed.error = "calibration failed: " + calibrated.solve.message;
      return failed;
    }
    ProxyFitOptions fit = options.fit;
    fit.spec = &spec;
    fit.initial = nullptr;
    fit.source = annotation_path;
    ProxyFitSummary summary;
    FitProxies(fit, calibrated.camera, &object, &summary);
    if (!summary.message.empty()) {
      failed.error = summary.message;
      return failed;
    }
    std::vector<Cuboid> initial;
    for (const ProxyInit& init : summary.init) initial.push_back(init.cuboid);
    ImageEvaluation e = EvaluateFittedObject(calibrated.camera, truth, spec, object, initial);
    e.annotation = annotation_path;
    e.focal_source = calibrated.focal_source;
    e.focal = calibrated.camera.focal;
    e.true_focal = truth.camera.focal;
    e.focal_sigma = calibrated.focal_sigma;
    e.focal_interval_68 = calibrated.focal_interval_68;
    const double sigma_log = std::log(calibrated.focal_interval_68[1] / e.focal);
    e.focal_in_68 = e.true_focal >= e.focal_interval_68[0] && e.true_focal <= e.focal_interval_68[1];
    e.focal_in_2sigma = std::isfinite(sigma_log) &&
                        std::abs(std::log(e.true_focal / e.focal)) <= 2.0 * sigma_log;
    e.fit_report = summary.BriefReport();
    for (size_t i = 0; i < e.components.size(); ++i) {
      e.components[i].init_method = summary.init[i].init_method;
    }
    if (!summary.solve.IsSolutionUsable()) {
      e.ok = false;
      e.error = summary.BriefReport();
    }
    return e;
  } catch (const InputError& error) {
    failed.error = error.what();
    return failed;
  }
}

DatasetEvaluation EvaluateDirectory(const std::string& dir, const EvaluationOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "not a folder");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (!entry.is_regular_file()) continue;
    const fs::path path = entry.path();
    const std::string name = path.filename().string();
    if (path.extension() != ".json" || name == "category.json") continue;
    if (name.size() > 11 && name.substr(name.size() - 11) == ".truth.json") continue;
    const fs::path truth = path.parent_path() / (path.stem().string() + ".truth.json");
    if (fs::exists(truth)) pairs.emplace_back(path.string(), truth.string());
  }
  if (pairs.empty()) {
    throw InputError(dir, "", "no *.json annotation with a <stem>.truth.json beside it");
  }
  std::sort(pairs.begin(), pairs.end());
  DatasetEvaluation result;
  for (const auto& [annotation, truth] : pairs) {
    result.images.push_back(EvaluateAnnotation(annotation, truth, options));
  }
  std::map<std::string, std::vector<const ImageEvaluation*>> by_category;
  std::vector<const ImageEvaluation*> all;
  for (const ImageEvaluation& image : result.images) {
    by_category[image.category].push_back(&image);
    all.push_back(&image);
  }
  for (const auto& [category, images] : by_category) {
    result.per_category.push_back(Summarise(images, category));
  }
  result.overall = Summarise(all, "");
  return result;
}

}  // namespace viewaware
