// The JSON of the solvers' results (App. A.1's camera, every solve's summary), written in
// one place: the camera (as in *.truth.json and --json), a solve summary (the trace's last
// line and --json's "summary"), and the calibration summary (`viewaware calibrate --json`). Keys in
// the documented order; non-finite numbers are written as null. Enums are spelled by their
// ToString.
#pragma once

#include <nlohmann/json.hpp>

#include "viewaware/calibration.h"
#include "viewaware/camera.h"
#include "viewaware/observer.h"

namespace viewaware {

// {"focal", "euler_zyx": [3], "translation": [3], "width", "height"}.
nlohmann::ordered_json CameraToJson(const Camera& camera);

// {"termination", "message", "iterations", "initial_cost", "final_cost", "time_s"}.
nlohmann::ordered_json SolveSummaryToJson(const SolveSummary& summary);

// {"camera", "focal_source", "focal_determined", "min_singular_value",
//  "min_singular_value_no_prior", "residuals": {"a1_equations", "a1_relative", "origin_px",
//  "up_px", "axis_px", "line_rms_px", "circle_rms_px", "rms_px"}, "summary", "warnings"}.
nlohmann::ordered_json CalibrationSummaryToJson(const CalibrationSummary& summary);

}  // namespace viewaware
