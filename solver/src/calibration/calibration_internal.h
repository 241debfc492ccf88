// Private pieces of calibration, exposed for the tests: the closed-form camera for a given f
// (DESIGN.md, "Known pitfalls") and the focal candidates from vanishing points.
#pragma once

#include <vector>

#include "viewaware/calibration.h"

namespace viewaware::internal {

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
