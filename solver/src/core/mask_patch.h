// Private to the solver: masks kept at a bounding box (Patch) and the one polygon rasteriser
// of the project, in the pixel convention of camera.h. Used by the scene model (§3.1) and by
// the import of part annotations (import/).
#pragma once

#include <opencv2/core.hpp>

#include "viewaware/geometry.h"

namespace viewaware::internal {

// A mask at a bounding box inside the image: image pixel (x, y) is
// mask(y - roi.y, x - roi.x); nothing is set outside roi. (Masks are built at their
// polygons' bounding boxes, so that the cost follows the parts' sizes, not the image's.)
struct Patch {
  cv::Rect roi;
  cv::Mat mask;  // CV_8UC1, roi-sized, 0 or 255
};

// The bounding box of a mask's non-zero pixels (empty for an empty mask).
cv::Rect MaskBounds(const cv::Mat& mask);
// The bounding box of a patch's pixels, in image coordinates.
cv::Rect MaskBounds(const Patch& patch);

// The patch's pixels inside `rect` (zero where the patch has none).
cv::Mat MaskIn(const Patch& patch, const cv::Rect& rect);

// Rasterises a polygon in the continuous pixel convention of camera.h: a pixel is inside when
// its centre is (even-odd rule, half-open spans), so abutting polygons share no pixel and a
// W x H box covers exactly W x H pixels. (cv::fillPoly also paints the boundary pixels.)
// The patch is the polygon's bounding box clipped to the width x height image.
Patch RasterisePolygon(const Polygon2d& polygon, int width, int height);

}  // namespace viewaware::internal
