// Errors of the calibration (App. A.1) and of the cuboid proxies (§3.2) against generated
// ground truth (<stem>.truth.json, viewaware/demo.h), for the initial and the
// structure-aware cuboids. The paper reports no such figures; this is our measurement.
//
// Lengths are reported as % of the object height (the largest z of the true boxes); the
// projected-cuboid IoU is the convex hull of the 8 projected corners against the component's
// annotated polygon, both in pixels.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "viewaware/calibration.h"
#include "viewaware/camera.h"
#include "viewaware/category.h"
#include "viewaware/demo.h"
#include "viewaware/geometry.h"
#include "viewaware/proxies.h"

namespace viewaware {

// IoU of the projected cuboid's convex hull and the polygon.
double ProjectedCuboidIoU(const Camera& camera, const Cuboid& cuboid, const Polygon2d& polygon);

// Structure residuals of a set of cuboids (one per component), the largest of each kind,
// world units: On |bottom_a - top_b| per (a, b_instance); OnGround |min z|; Symmetry
// |rf(c_a) - c_b| with the nearest mirrored partner. -1 when the spec has none present.
struct StructureResiduals {
  double on = -1.0, on_ground = -1.0, symmetry = -1.0;
};
StructureResiduals MeasureStructure(const CategorySpec& spec, const ImageObject& object,
                                    const std::vector<Cuboid>& cuboids);

// A component counts as box-like when its true box's projection has at least this IoU with
// its polygon: the parts a cuboid proxy can represent (not tori, swept wings, star bases).
constexpr double kBoxLikeTrueIoU = 0.9;

struct CuboidSetErrors {
  double median_iou = 0.0;               // over components
  // Over the box-like components only: those whose true box, projected with the true camera,
  // explains their polygon (IoU >= kBoxLikeTrueIoU). -1 when there are none.
  double median_iou_box_like = -1.0;
  double median_center_error_pct = -1;   // over components with a true box; -1 when none
  double on_pct = -1, on_ground_pct = -1, symmetry_pct = -1;  // StructureResiduals / height
};

struct ComponentErrors {
  std::string component;
  InitMethod init_method = InitMethod::kHexagon;
  double iou_initial = 0.0, iou_fitted = 0.0;
  double center_error_initial_pct = -1, center_error_fitted_pct = -1;  // -1: no truth
};

struct ImageEvaluation {
  std::string annotation;  // the LabelMe path
  std::string category;
  bool ok = false;         // false: `error` says why (calibration or fit failed, bad input)
  std::string error;
  double focal_error_pct = 0.0;
  double rotation_error_deg = 0.0;
  double origin_px = 0.0, up_px = 0.0;  // |estimated - true| projections of (0,0,0), (0,0,1)
  double object_height = 0.0;           // world units
  FocalSource focal_source = FocalSource::kPrior;  // the calibration's
  // f's uncertainty against the truth (CalibrationSummary::focal_sigma): the true f inside
  // the 68 % interval, and inside the 2-sigma one (f * exp(-+2 sigma_log_f)).
  double focal = 0.0, true_focal = 0.0, focal_sigma = 0.0;
  std::array<double, 2> focal_interval_68{};
  bool focal_in_68 = false, focal_in_2sigma = false;
  // The IoU ceiling: median IoU of the TRUE boxes, projected with the true camera, against
  // the polygons. Parts that are not boxes (cylinders, turned legs) keep it below 1, and no
  // cuboid proxy can be expected to beat it by much.
  double true_box_iou = 0.0;
  CuboidSetErrors initial, fitted;
  std::vector<ComponentErrors> components;
  std::string fit_report;               // ProxyFitSummary::BriefReport()
};

// Errors of an already calibrated and fitted object (`object` holds the fitted proxies;
// `initial` one cuboid per component) against the truth.
ImageEvaluation EvaluateFittedObject(const Camera& camera, const DemoTruth& truth,
                                     const CategorySpec& spec, const ImageObject& object,
                                     const std::vector<Cuboid>& initial);

struct EvaluationOptions {
  ProxyFitOptions fit;         // spec and initial are ignored (taken per image)
  double focal_prior = 0;      // > 0: the calibration's focal prior (pixels), as --focal
  bool hold_focal = false;     // hold f at focal_prior (needs focal_prior > 0)
  std::array<double, 5> distortion{};  // the lens's, as CalibrationOptions::distortion
  std::string category;        // "": category.json beside each annotation
};

// Loads, calibrates (Calibrate), fits (FitProxies) and evaluates one annotation.
ImageEvaluation EvaluateAnnotation(const std::string& annotation_path,
                                   const std::string& truth_path,
                                   const EvaluationOptions& options);

struct EvaluationMedians {
  std::string category;  // "" for all images
  int images = 0, failed = 0;
  double focal_error_pct = 0, rotation_error_deg = 0, origin_px = 0, up_px = 0;
  double true_box_iou = 0;          // median of ImageEvaluation::true_box_iou
  // The calibration of f's uncertainty: the share of the evaluated images whose true f lies
  // inside the 68 % interval (ideally 0.68) and inside 2 sigma (ideally 0.95).
  double focal_coverage_68 = 0, focal_coverage_2sigma = 0;
  CuboidSetErrors initial, fitted;  // medians of the per-image figures
};

struct DatasetEvaluation {
  std::vector<ImageEvaluation> images;
  std::vector<EvaluationMedians> per_category;
  EvaluationMedians overall;
};

// Every *.json annotation under `dir` (recursively) with a <stem>.truth.json beside it.
// Throws InputError when `dir` is not a folder or holds no such pair.
DatasetEvaluation EvaluateDirectory(const std::string& dir, const EvaluationOptions& options);

}  // namespace viewaware
