// A part's polygon from a box: GrabCut on the box and a ring of context around it, the largest
// connected foreground region's outer boundary, Douglas-Peucker to the vertex budget.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <vector>

#include "assist/assist_internal.h"
#include "core/cv_bridge.h"
#include <opencv2/imgproc.hpp>

#include "viewaware/assist.h"
#include "viewaware/errors.h"

namespace viewaware {
namespace {

constexpr char kOrigin[] = "outline";

constexpr int kMinContextPx = 4;      // the context ring is at least this wide (full size)
constexpr int kMinModelPixels = 16;   // fewest pixels each of GrabCut's two colour models needs
constexpr int kBoundaryUpsample = 4;  // the boundary is traced on a 4x mask: 1/8 px off the edge
constexpr double kMinToleranceFullPx = 1.0;

// The pixels whose centres lie in [min, max) of the continuous box (not clipped).
cv::Rect PixelsInBox(const Eigen::AlignedBox2d& box) {
  const auto first = [](double edge) {
    return static_cast<int>(std::clamp(std::ceil(edge - 0.5), -1e9, 1e9));
  };
  const int x0 = first(box.min().x()), x1 = first(box.max().x());
  const int y0 = first(box.min().y()), y1 = first(box.max().y());
  return cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
}

cv::Mat RgbOf(const Image& image, const cv::Rect& region) {
  const cv::Mat view = internal::MatView(image)(region);
  cv::Mat rgb;
  if (image.channels == 3) return view.clone();
  cv::cvtColor(view, rgb, image.channels == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_RGBA2RGB);
  return rgb;
}

// The work region (box + context) at the scale GrabCut runs at.
struct WorkRegion {
  cv::Rect in_image;  // full-size pixels
  double scale = 1.0;
  cv::Size size;  // pixels at `scale`

  cv::Point2d ToWork(const Eigen::Vector2d& pixel) const {  // continuous coordinates
    return {(pixel.x() - in_image.x) * scale, (pixel.y() - in_image.y) * scale};
  }
};

WorkRegion MakeWorkRegion(const cv::Rect& box_pixels, const Image& image,
                          const OutlineOptions& options) {
  const int context = std::max(
      kMinContextPx, static_cast<int>(std::lround(options.context_fraction *
                                                  std::max(box_pixels.width, box_pixels.height))));
  WorkRegion work;
  work.in_image = cv::Rect(box_pixels.x - context, box_pixels.y - context,
                           box_pixels.width + 2 * context, box_pixels.height + 2 * context) &
                  cv::Rect(0, 0, image.width, image.height);
  const double area = static_cast<double>(work.in_image.area());
  work.scale = std::min(1.0, std::sqrt(options.max_work_pixels / area));
  // cv::resize's own size for (fx, fy) = (scale, scale), which it then maps exactly by scale.
  work.size = cv::Size(cv::saturate_cast<int>(work.in_image.width * work.scale),
                       cv::saturate_cast<int>(work.in_image.height * work.scale));
  return work;
}

void PaintStrokes(const std::vector<Stroke>& strokes, const WorkRegion& work, int label,
                  cv::Mat* labels) {
  constexpr int kShift = 4;  // fixed-point drawing, 1/16 px
  const auto point = [&](const Eigen::Vector2d& p) {
    const cv::Point2d q = work.ToWork(p) - cv::Point2d(0.5, 0.5);  // OpenCV: centres at integers
    return cv::Point(static_cast<int>(std::lround(q.x * (1 << kShift))),
                     static_cast<int>(std::lround(q.y * (1 << kShift))));
  };
  for (const Stroke& stroke : strokes) {
    const int radius = std::max(1, static_cast<int>(std::lround(stroke.radius_px * work.scale)));
    for (size_t i = 0; i < stroke.points.size(); ++i) {
      const cv::Point from = point(stroke.points[i]);
      const cv::Point to = point(stroke.points[std::min(i + 1, stroke.points.size() - 1)]);
      cv::line(*labels, from, to, cv::Scalar(label), 2 * radius + 1, cv::LINE_8, kShift);
    }
  }
}

// The claimed pixels of the work region at its scale (non-zero = claimed); empty: none.
cv::Mat ClaimedInWork(const WorkRegion& work, const OutlineOptions& options) {
  if (options.claimed_mask.empty()) return cv::Mat();
  cv::Mat claimed;
  cv::resize(internal::MatView(options.claimed_mask)(work.in_image), claimed, cv::Size(),
             work.scale, work.scale, cv::INTER_NEAREST);
  return claimed;
}

// GrabCut's initial labels: background outside the box, probable foreground inside it,
// (probable) background where claimed, then the strokes.
cv::Mat InitialLabels(const Eigen::AlignedBox2d& box, const WorkRegion& work,
                      const cv::Mat& claimed, const OutlineOptions& options) {
  cv::Mat labels(work.size, CV_8UC1, cv::Scalar(cv::GC_BGD));
  const Eigen::Vector2d offset(work.in_image.x, work.in_image.y);
  const Eigen::AlignedBox2d box_in_work((box.min() - offset) * work.scale,
                                        (box.max() - offset) * work.scale);
  const cv::Rect inside = PixelsInBox(box_in_work) & cv::Rect(cv::Point(0, 0), work.size);
  labels(inside).setTo(cv::GC_PR_FGD);
  if (!claimed.empty()) {
    cv::Mat claimed_inside = cv::Mat::zeros(work.size, CV_8UC1);
    claimed(inside).copyTo(claimed_inside(inside));
    labels.setTo(options.claimed_definite ? cv::GC_BGD : cv::GC_PR_BGD, claimed_inside);
  }
  PaintStrokes(options.background_strokes, work, cv::GC_BGD, &labels);
  PaintStrokes(options.foreground_strokes, work, cv::GC_FGD, &labels);
  return labels;
}

// GrabCut's two colour models (5-component GMMs) learnt from the pixels labelled background
// and foreground, leaving out claimed pixels: their colours (another part's, often of the same
// material) say nothing about what surrounds this part. Claimed pixels are used only when too
// few background pixels are left without them. False when a model would have too few pixels.
bool LearnModels(const cv::Mat& rgb, const cv::Mat& labels, const cv::Mat& claimed,
                 cv::Mat* background_model, cv::Mat* foreground_model) {
  constexpr int kMaxSamples = 10000;  // pixels sampled for both models, evenly strided
  std::vector<cv::Vec3b> colours[2];
  for (bool use_claimed : {false, true}) {
    colours[0].clear();
    colours[1].clear();
    const int total = rgb.rows * rgb.cols;
    const int stride = std::max(1, total / kMaxSamples);
    for (int index = 0; index < total; index += stride) {
      const int y = index / rgb.cols, x = index % rgb.cols;
      const bool is_claimed = !claimed.empty() && claimed.at<std::uint8_t>(y, x) != 0;
      if (is_claimed && !use_claimed) continue;
      colours[labels.at<std::uint8_t>(y, x) & 1].push_back(rgb.at<cv::Vec3b>(y, x));
    }
    if (colours[0].size() >= kMinModelPixels) break;
  }
  if (colours[0].size() < kMinModelPixels || colours[1].size() < kMinModelPixels) return false;
  cv::Mat strip(1, static_cast<int>(colours[0].size() + colours[1].size()), CV_8UC3);
  cv::Mat strip_labels(strip.size(), CV_8UC1);
  int column = 0;
  for (int model = 0; model < 2; ++model) {
    for (const cv::Vec3b& colour : colours[model]) {
      strip.at<cv::Vec3b>(0, column) = colour;
      strip_labels.at<std::uint8_t>(0, column++) = model == 0 ? cv::GC_BGD : cv::GC_FGD;
    }
  }
  // iterCount 0: only the models' initialisation (k-means on each set of colours).
  cv::grabCut(strip, strip_labels, cv::Rect(), *background_model, *foreground_model, 0,
              cv::GC_INIT_WITH_MASK);
  return true;
}

// GrabCut's iterations with the models relearnt by LearnModels before each graph cut (until
// the foreground is almost gone: the labels then say so).
void Segment(const cv::Mat& rgb, const cv::Mat& claimed, int iterations, cv::Mat* labels) {
  cv::theRNG().state = 0x12345678;  // k-means' seeds: the same outline for the same input
  cv::Mat background_model, foreground_model;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    if (!LearnModels(rgb, *labels, claimed, &background_model, &foreground_model)) return;
    cv::grabCut(rgb, *labels, cv::Rect(), background_model, foreground_model, 1,
                cv::GC_EVAL_FREEZE_MODEL);
  }
}

// The largest 8-connected region of a 0/non-zero mask, as 0/255; empty when there is none.
cv::Mat LargestRegion(const cv::Mat& foreground, int* pixels) {
  cv::Mat components, stats, centroids;
  const int count = cv::connectedComponentsWithStats(foreground, components, stats, centroids, 8);
  int best = 0;
  for (int label = 1; label < count; ++label) {
    if (best == 0 ||
        stats.at<int>(label, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) {
      best = label;
    }
  }
  *pixels = best == 0 ? 0 : stats.at<int>(best, cv::CC_STAT_AREA);
  return best == 0 ? cv::Mat() : cv::Mat(components == best);
}

// The region's outer boundary in full-size image coordinates, traced through the boundary
// pixels of a kBoundaryUpsample-times larger copy (so it runs 1/(2 kBoundaryUpsample) work
// pixel inside the pixel edges instead of half a pixel).
std::vector<cv::Point2f> OuterBoundary(const cv::Mat& region, const WorkRegion& work) {
  cv::Mat fine;
  cv::resize(region, fine, cv::Size(), kBoundaryUpsample, kBoundaryUpsample, cv::INTER_NEAREST);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(fine, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const auto largest = std::max_element(
      contours.begin(), contours.end(),
      [](const auto& a, const auto& b) { return cv::contourArea(a) < cv::contourArea(b); });
  std::vector<cv::Point2f> boundary;
  if (largest == contours.end()) return boundary;
  const double to_full = 1.0 / (kBoundaryUpsample * work.scale);
  for (const cv::Point& p : *largest) {
    boundary.emplace_back(static_cast<float>(work.in_image.x + (p.x + 0.5) * to_full),
                          static_cast<float>(work.in_image.y + (p.y + 0.5) * to_full));
  }
  return boundary;
}

// Douglas-Peucker with the smallest tolerance >= kMinToleranceFullPx (to 1 %, by bisection)
// whose polygon has at most max_vertices vertices.
std::vector<cv::Point2f> SimplifyToBudget(const std::vector<cv::Point2f>& boundary,
                                          int max_vertices, double* tolerance) {
  std::vector<cv::Point2f> polygon;
  const auto fits = [&](double epsilon) {
    cv::approxPolyDP(boundary, polygon, epsilon, /*closed=*/true);
    return static_cast<int>(polygon.size()) <= max_vertices;
  };
  double low = kMinToleranceFullPx, high = low;
  if (!fits(low)) {
    while (!fits(high)) {
      low = high;
      high *= 2.0;
    }
    while (high - low > 0.01 * high) {
      const double middle = 0.5 * (low + high);
      (fits(middle) ? high : low) = middle;
    }
  }
  fits(high);
  *tolerance = high;
  return polygon;
}

// The polygon of the largest region of `foreground` (work pixels, non-zero = in): its
// pixel count, boundary and simplification into `result`, or why there is none.
void PolygonOfLargestRegion(const cv::Mat& foreground, const WorkRegion& work, int max_vertices,
                            OutlineResult* result) {
  int pixels = 0;
  const cv::Mat region = LargestRegion(foreground, &pixels);
  result->region_pixels = static_cast<int>(std::lround(pixels / (work.scale * work.scale)));
  if (region.empty()) {
    result->message = "no foreground region";
    return;
  }
  const std::vector<cv::Point2f> polygon =
      SimplifyToBudget(OuterBoundary(region, work), max_vertices, &result->tolerance_px);
  if (polygon.size() < 3) {
    result->message = "the foreground region is too thin for a polygon";
    return;
  }
  for (const cv::Point2f& p : polygon) result->polygon.emplace_back(p.x, p.y);
  if (SignedArea(result->polygon) < 0.0) {
    std::reverse(result->polygon.begin(), result->polygon.end());
  }
}

void CheckInputs(const Image& image, const Eigen::AlignedBox2d& box,
                 const OutlineOptions& options) {
  internal::CheckImageAndOptions(kOrigin, image, options);
  const auto& claimed = options.claimed_mask;
  if (!claimed.empty() &&
      (claimed.width != image.width || claimed.height != image.height || claimed.channels != 1)) {
    throw InputError(kOrigin, "claimed_mask",
                     "must be a 1-channel " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + " mask, got " +
                         std::to_string(claimed.width) + "x" + std::to_string(claimed.height) +
                         "x" + std::to_string(claimed.channels));
  }
  if (!box.min().allFinite() || !box.max().allFinite()) {
    throw InputError(kOrigin, "box", "not finite");
  }
  const cv::Rect pixels = PixelsInBox(box);
  if (pixels.empty()) throw InputError(kOrigin, "box", "empty: it holds no pixel centre");
  if ((pixels & cv::Rect(0, 0, image.width, image.height)).empty()) {
    throw InputError(kOrigin, "box",
                     "outside the " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + " image");
  }
}

}  // namespace

bool OutlineOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (max_vertices < 3) return fail("max_vertices must be at least 3");
  if (iterations < 1 || iterations > 20) return fail("iterations must be in 1..20");
  if (!(context_fraction >= 0.0 && context_fraction <= 4.0)) {
    return fail("context_fraction must be in [0, 4]");
  }
  if (max_work_pixels < 1024) return fail("max_work_pixels must be at least 1024");
  for (const auto* strokes : {&foreground_strokes, &background_strokes}) {
    for (const Stroke& stroke : *strokes) {
      if (stroke.points.empty()) return fail("a stroke has no points");
      if (!(stroke.radius_px > 0.0 && stroke.radius_px <= 1000.0)) {
        return fail("a stroke's radius_px must be in (0, 1000]");
      }
      for (const Eigen::Vector2d& p : stroke.points) {
        if (!p.allFinite()) return fail("a stroke point is not finite");
      }
    }
  }
  return true;
}

OutlineResult OutlinePart(const Image& image, const Eigen::AlignedBox2d& box,
                          const OutlineOptions& options) {
  CheckInputs(image, box, options);
  const cv::Rect box_pixels = PixelsInBox(box) & cv::Rect(0, 0, image.width, image.height);
  const WorkRegion work = MakeWorkRegion(box_pixels, image, options);
  const cv::Mat claimed = ClaimedInWork(work, options);  // left out of the colour models
  cv::Mat labels = InitialLabels(box, work, claimed, options);
  const auto count = [&](int a, int b) {
    return cv::countNonZero(labels == a) + cv::countNonZero(labels == b);
  };
  if (count(cv::GC_BGD, cv::GC_PR_BGD) < kMinModelPixels) {
    throw InputError(kOrigin, "box",
                     "covers the whole image: nothing outside it to learn the background from "
                     "(draw a smaller box or background strokes)");
  }
  OutlineResult result;
  result.work_scale = work.scale;
  if (count(cv::GC_FGD, cv::GC_PR_FGD) < kMinModelPixels) {
    result.message = "the box holds almost nothing but claimed pixels and background strokes";
    return result;
  }
  cv::Mat rgb = RgbOf(image, work.in_image);
  if (work.scale < 1.0) {
    cv::resize(rgb.clone(), rgb, cv::Size(), work.scale, work.scale, cv::INTER_AREA);
  }
  Segment(rgb, options.claimed_definite ? claimed : cv::Mat(), options.iterations, &labels);
  PolygonOfLargestRegion(labels & 1, work, options.max_vertices, &result);  // FGD, PR_FGD: odd
  if (result.region_pixels == 0) result.message = "GrabCut found no foreground in the box";
  return result;
}

Polygon2d MaskOutline(const Image& mask, int max_vertices, double* tolerance_px) {
  assert(mask.channels == 1 && max_vertices >= 3 && "a 1-channel mask and a budget of 3 or more");
  if (mask.empty()) return {};
  WorkRegion whole;
  whole.in_image = cv::Rect(0, 0, mask.width, mask.height);
  whole.size = whole.in_image.size();
  OutlineResult result;
  PolygonOfLargestRegion(internal::MatView(mask) != 0, whole, max_vertices, &result);
  if (tolerance_px != nullptr) *tolerance_px = result.tolerance_px;
  return result.polygon;
}

}  // namespace viewaware
