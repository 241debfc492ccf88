// The calibration contract the app codes against (the `calib` branch's
// viewaware/calibration.h). When the solver has it, this header is just that header; until
// then it declares the subset the app uses, with the same names and meanings, implemented by
// the stand-in in fallback_calibration.cpp (closed-form R(f) + a small LM).
#pragma once

#if VIEWAWARE_SOLVER_HAS_CALIBRATE
#include "viewaware/calibration.h"
#else

#include <array>
#include <string>
#include <vector>

#include "viewaware/camera.h"
#include "viewaware/observer.h"
#include "viewaware/scene.h"

namespace viewaware {

struct CalibrationOptions {
  double focal_prior = 0.0;         // f prior (pixels); <= 0: 1.2 * max(width, height)
  double focal_prior_weight = 0.1;  // residual = weight * (f - prior) / prior (pixel-equivalent)
  bool hold_focal = false;          // keep f = focal_prior fixed (needs focal_prior > 0)
  double axis_weight = 1.0;         // weight of the axis-direction residuals (pixels)
  double line_weight = 1.0;         // weight of parallel line residuals (pixels)
  int max_iterations = 100;         // Levenberg-Marquardt iterations
  std::string source;               // the annotation's path: trace header, error messages
  std::vector<SolverObserver*> observers;  // non-owning

  bool IsValid(std::string* why) const;
};

struct CalibrationResiduals {
  std::array<double, 7> a1_equations{};  // raw values (0 at an exact solution)
  std::array<double, 7> a1_relative{};   // each divided by the sum of |its terms|
  double origin_px = 0.0;
  double up_px = 0.0;
  std::array<double, 3> axis_px{};
  std::array<double, 3> line_rms_px{};
  double rms_px = 0.0;
};

struct CalibrationSummary {
  Camera camera;
  std::string focal_source;       // "vanishing_points", "prior", "fixed"
  bool focal_determined = false;  // f fixed by data or the user
  double min_singular_value = 0.0;
  double min_singular_value_no_prior = 0.0;
  CalibrationResiduals residuals;
  SolveSummary solve;
  std::vector<std::string> warnings;

  std::string BriefReport() const;
};

bool Calibrate(const CalibrationOptions& options, const CoordinateFrame& frame, int width,
               int height, CalibrationSummary* summary);

struct FocalValleyPoint {
  double focal = 0.0;
  double frame_cost = 0.0;
  double line_cost = 0.0;
  bool valid = false;
};
std::vector<FocalValleyPoint> FocalValley(const CalibrationOptions& options,
                                          const CoordinateFrame& frame, int width, int height,
                                          const std::vector<double>& focals);

void EvaluateA1Equations(const Camera& camera, const CoordinateFrame& frame,
                         std::array<double, 7>* equations, std::array<double, 7>* relative);

}  // namespace viewaware

#endif
