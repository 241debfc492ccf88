// Private pieces of calibration, exposed for the tests: the frame-only solve that Calibrate
// runs (its silhouette rounds and the final solve), the silhouette edges, the closed-form
// camera for a given f (DESIGN.md, "Known pitfalls") and the focal candidates from vanishing
// points.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "viewaware/calibration.h"

namespace viewaware::internal {

// Calibrate without silhouettes: the frame, its parallel lines and circles, and
// options.extra_lines. With focal_prior_sigma > 0 (and not hold_focal), the MAP rounds of
// CalibrationOptions::focal_prior_sigma: a quiet solve estimates the noise, which sets the
// prior's and the extra lines' weights for the next, noise_rounds times; the observers see
// the last. The contract of Calibrate (bad options in the summary, InputError for bad input).
bool CalibrateFrame(const CalibrationOptions& options, const CoordinateFrame& frame, int width,
                    int height, CalibrationSummary* summary);

// Edges of box-like silhouettes as lines per axis (x, y, z): each silhouette whose area is at
// least options.silhouette_box_like of its hexagon's (hexagon.h) gives the hexagon edges that
// are long (silhouette_min_edge_px), straight (at least silhouette_min_coverage of the edge
// within silhouette_max_fit_px of the outline) and point, within tolerance_rad, at the
// vanishing point of an axis under `camera`.
std::array<std::vector<Segment2d>, 3> SilhouetteLines(const CalibrationOptions& options,
                                                      const std::vector<Polygon2d>& silhouettes,
                                                      const Camera& camera, double tolerance_rad);

// Every camera with focal length f whose rotation satisfies r_i . n_i = 0 for the three axis
// lines (n_i = normalize(K^T l_i)), whose projected axes point along the drawn directions,
// and whose translation t = lambda K^-1 (o, 1) puts origin and up in front (lambda from the
// up point, least squares). r_3 is swept over the plane orthogonal to n_3: the condition on
// r_2 = r_3 x r_1 with r_1 ~ r_3 x n_1 is a trigonometric quadratic in the sweep angle with
// at most 4 roots, each with two signs of r_1. When no exact root exists at this f (the
// family (f, R(f)) does not reach it), the nearest angle is used.
std::vector<Camera> ClosedFormCameras(const CoordinateFrame& frame, double focal, int width,
                                      int height);

// Vanishing points per axis from the parallel lines (each axis with at least one parallel
// line also uses its axis segment), and f from every orthogonal pair (median when several).
// Returns false when no pair gives a real f.
bool FocalFromVanishingPoints(const std::array<std::vector<Segment2d>, 3>& lines,
                              const CoordinateFrame& frame, int width, int height,
                              double* focal, std::vector<std::string>* notes);

}  // namespace viewaware::internal
