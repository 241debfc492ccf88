// The BFS 2D conjoin (§3.3, 2), layering by depth with feathered seams, and Compose().
#include <png.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <numeric>

#include "compose/compose_cv.h"
#include "compose/compose_internal.h"
#include "core/cv_bridge.h"
#include "viewaware/compose.h"

namespace viewaware {
namespace {

using Eigen::Vector2d;

bool MaskAt(const Image& mask, const Vector2d& p) {
  const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  if (x < 0 || y < 0 || x >= mask.width || y >= mask.height) return false;
  return *mask.at(x, y) >= 128;
}

// The outline of a mask: centres of its boundary pixels.
std::vector<Vector2d> Outline(const Image& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::Mat copy = internal::MatView(mask).clone();
  cv::findContours(copy, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::vector<Vector2d> points;
  for (const auto& contour : contours) {
    for (const cv::Point& p : contour) points.emplace_back(p.x + 0.5, p.y + 0.5);
  }
  return points;
}

Vector2d Nearest(const std::vector<Vector2d>& points, const Vector2d& p) {
  Vector2d best = p;
  double best_distance = std::numeric_limits<double>::infinity();
  for (const Vector2d& q : points) {
    const double d = (q - p).squaredNorm();
    if (d < best_distance) {
      best_distance = d;
      best = q;
    }
  }
  return best;
}

std::vector<Vector2d> Shifted(const std::vector<Vector2d>& points, const Vector2d& by) {
  std::vector<Vector2d> out;
  out.reserve(points.size());
  for (const Vector2d& p : points) out.push_back(p + by);
  return out;
}

// Whether component a is in front of component b where their warped masks overlap (inside
// the boxes ra, rb): per sampled overlap pixel, the base camera's ray through it meets both
// conjoined proxies, and the nearer hit votes. +1: a in front, -1: b in front, 0: no overlap
// (or no pixel where the ray meets both proxies) or a tie.
int FrontOf(const Composition& composition, int a, int b, const cv::Rect& ra, const cv::Rect& rb) {
  const cv::Rect common = ra & rb;
  if (common.area() == 0) return 0;
  const ComposedComponent& pa = composition.components[a];
  const ComposedComponent& pb = composition.components[b];
  const Camera& camera = composition.base_camera;
  const Eigen::Vector3d eye = camera.camera_center_in_world();
  // About 400 samples at most, on a regular grid over the common box.
  const int stride = std::max(1, static_cast<int>(std::sqrt(common.area() / 400.0)));
  int votes = 0;
  for (int y = common.y; y < common.y + common.height; y += stride) {
    const std::uint8_t* ma = pa.warped_mask.at(0, y);
    const std::uint8_t* mb = pb.warped_mask.at(0, y);
    for (int x = common.x; x < common.x + common.width; x += stride) {
      if (ma[x] == 0 || mb[x] == 0) continue;
      const Eigen::Vector3d ray = camera.RayDirectionInWorld({x + 0.5, y + 0.5});
      Eigen::Vector3d ha, hb;
      if (!internal::IntersectRayBox(eye, ray, pa.conjoined, &ha) ||
          !internal::IntersectRayBox(eye, ray, pb.conjoined, &hb)) {
        continue;
      }
      votes += (ha - eye).squaredNorm() < (hb - eye).squaredNorm() ? 1 : -1;
    }
  }
  return votes > 0 ? 1 : votes < 0 ? -1 : 0;
}

// Far to near. z_test: every overlapping pair ordered by FrontOf (a per-pixel z-test of the
// conjoined proxies where the two are painted over each other), the rest and any cycle by
// the depth of the proxies' centres; otherwise (direct: no 3D) by those depths alone. The
// centres alone put a cup's handle, whose centre lies beyond the body's when it is seen
// from the side, behind the body even where its proxy is in front of the body's.
std::vector<int> PaintOrder(const Composition& composition, const std::vector<cv::Rect>& boxes,
                            bool z_test) {
  const std::vector<ComposedComponent>& parts = composition.components;
  const int n = static_cast<int>(parts.size());
  std::vector<int> by_depth(n);
  std::iota(by_depth.begin(), by_depth.end(), 0);
  std::stable_sort(by_depth.begin(), by_depth.end(),
                   [&](int a, int b) { return parts[a].depth > parts[b].depth; });
  if (!z_test) return by_depth;
  // behind[i]: the components that must be painted before i (they are behind it).
  std::vector<std::vector<int>> behind(n);
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const int front = FrontOf(composition, a, b, boxes[a], boxes[b]);
      if (front > 0) behind[a].push_back(b);
      if (front < 0) behind[b].push_back(a);
    }
  }
  std::vector<int> order;
  std::vector<bool> placed(n, false);
  while (static_cast<int>(order.size()) < n) {
    int next = -1;
    for (int i : by_depth) {  // the farthest component with nothing left behind it
      if (placed[i]) continue;
      const bool ready = std::all_of(behind[i].begin(), behind[i].end(),
                                     [&](int j) { return placed[j]; });
      if (ready) {
        next = i;
        break;
      }
    }
    if (next < 0) {  // a cycle: the farthest remaining
      for (int i : by_depth) {
        if (!placed[i]) {
          next = i;
          break;
        }
      }
    }
    placed[next] = true;
    order.push_back(next);
  }
  return order;
}

}  // namespace

void Conjoin2d(const ComposeOptions& options, Composition* composition) {
  std::vector<ComposedComponent>& parts = composition->components;
  composition->bfs.clear();
  for (ComposedComponent& part : parts) {
    part.translation_px = Vector2d::Zero();
    part.bfs_order = -1;
  }
  if (parts.empty()) return;
  int root = 0;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].type == composition->category.base_type) {
      root = static_cast<int>(i);
      break;
    }
  }
  std::vector<std::vector<Vector2d>> outlines(parts.size());
  std::vector<bool> outlined(parts.size(), false);
  int order = 0;
  parts[root].bfs_order = order++;
  std::deque<int> queue = {root};
  while (!queue.empty()) {
    const int j = queue.front();
    queue.pop_front();
    for (size_t p = 0; p < composition->pairs.size(); ++p) {
      const SlotPair& pair = composition->pairs[p];
      if (pair.a != j && pair.b != j) continue;
      const int i = pair.a == j ? pair.b : pair.a;
      if (parts[i].bfs_order >= 0) continue;
      const Slot& slot_i = parts[i].slots[pair.a == i ? pair.slot_a : pair.slot_b];
      const Slot& slot_j = parts[j].slots[pair.a == j ? pair.slot_a : pair.slot_b];
      BfsStep step;
      step.from = j;
      step.to = i;
      step.pair = static_cast<int>(p);
      if (!slot_i.warped_contact_points_px.empty() && !slot_j.warped_contact_points_px.empty()) {
        const std::vector<Vector2d> target =
            Shifted(slot_j.warped_contact_points_px, parts[j].translation_px);
        Vector2d d = internal::Centroid(target) - internal::Centroid(slot_i.warped_contact_points_px);
        if (!outlined[j]) {
          outlines[j] = Outline(parts[j].warped_mask);
          outlined[j] = true;
        }
        // Points outside j's silhouette move onto its boundary, by their mean push, until
        // all are inside (or the rounds run out). "Outside" means farther from j's boundary
        // than the scene's contact tolerance, and such a point moves to that distance: the
        // contact points are samples of both outlines within the tolerance of each other
        // (BuildContactGraph), so half of them lie up to that far outside the partner by
        // construction. Pushing those onto the boundary too moved every part 1-2 px off
        // the matched slot-point centres (the median contact gap was 1.56 px).
        const double tolerance = options.scene.contact_tolerance_px;
        for (int round = 0; round < options.bfs_iterations && !outlines[j].empty(); ++round) {
          Vector2d push = Vector2d::Zero();
          int outside = 0;
          for (const Vector2d& q : slot_i.warped_contact_points_px) {
            const Vector2d at = q + d - parts[j].translation_px;  // in j's warped frame
            if (MaskAt(parts[j].warped_mask, at)) continue;
            const Vector2d to_boundary = Nearest(outlines[j], at) - at;
            const double distance = to_boundary.norm();
            if (distance <= tolerance) continue;
            push += to_boundary * (1.0 - tolerance / distance);
            ++outside;
          }
          if (outside == 0 || push.norm() / outside < 0.05) break;
          d += push / outside;
          step.iterations = round + 1;
        }
        parts[i].translation_px = d;
      }
      step.translation_px = parts[i].translation_px;
      parts[i].bfs_order = order++;
      composition->bfs.push_back(step);
      queue.push_back(i);
    }
  }
  for (const ComposedComponent& part : parts) {
    if (part.bfs_order < 0) {
      composition->warnings.push_back(part.name + " is not reached from the base by slot pairs");
    }
  }
}

void Layer(const ComposeOptions& options, Composition* composition) {
  std::vector<ComposedComponent>& parts = composition->components;
  const Camera& camera = composition->base_camera;
  const int width = camera.width, height = camera.height;
  for (ComposedComponent& part : parts) {
    const Cuboid& box = options.direct ? part.proxy : part.conjoined;
    part.depth = camera.Depth(box.center);
  }

  // Premultiplied colour and coverage, painted over per component inside its warped box.
  std::vector<float> premultiplied(static_cast<size_t>(width) * height * 3, 0.0f);
  std::vector<float> alpha(static_cast<size_t>(width) * height, 0.0f);
  composition->labels = Image(width, height, 1);
  for (size_t k = 0; k < parts.size(); ++k) {
    parts[k].label = static_cast<int>(std::lround(255.0 * (k + 1) / parts.size()));
  }
  // Two passes in depth order: first every component's whole (warped) mask, then only the
  // pixels its own source saw (visible_mask). Pixels occluded in a source were inpainted: they
  // show only where no other component has seen pixels of its own.
  std::vector<cv::Mat> visible(parts.size());
  std::vector<cv::Rect> boxes(parts.size());
  const float feather = static_cast<float>(options.feather_px);
  auto paint = [&](const cv::Mat& texture, const cv::Mat& mask, const cv::Rect& roi, int label) {
    if (roi.area() == 0) return;
    cv::Mat weight;
    if (feather > 0.0f) {
      // Distance to the nearest pixel outside the mask; the box keeps a zero border.
      cv::distanceTransform(mask(roi), weight, cv::DIST_L2, 3);
    }
    for (int y = 0; y < roi.height; ++y) {
      const std::uint8_t* m = mask.ptr<std::uint8_t>(roi.y + y) + roi.x;
      const cv::Vec3b* c = texture.ptr<cv::Vec3b>(roi.y + y) + roi.x;
      std::uint8_t* l = composition->labels.at(roi.x, roi.y + y);
      for (int x = 0; x < roi.width; ++x) {
        if (m[x] == 0) continue;
        l[x] = static_cast<std::uint8_t>(label);
        const float w =
            feather > 0.0f ? std::min(weight.at<float>(y, x) / feather, 1.0f) : 1.0f;
        const size_t i = static_cast<size_t>(roi.y + y) * width + roi.x + x;
        for (int ch = 0; ch < 3; ++ch) {
          premultiplied[3 * i + ch] = w * c[x][ch] + (1.0f - w) * premultiplied[3 * i + ch];
        }
        alpha[i] = w + (1.0f - w) * alpha[i];
      }
    }
  };
  for (size_t index = 0; index < parts.size(); ++index) {
    ComposedComponent& part = parts[index];
    const Component& component =
        composition->sources[part.source]->object.components[part.component];
    Eigen::Matrix<double, 2, 3> affine = part.affine;
    affine.col(2) += part.translation_px;
    const cv::Mat m = internal::WarpMatrix(affine);
    Eigen::Vector2d lo = component.silhouette.front(), hi = lo;
    for (const Eigen::Vector2d& p : component.silhouette) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const cv::Rect roi = internal::WarpedBounds(affine, lo, hi, width, height);
    boxes[index] = roi;
    part.warped_texture = Image(width, height, 3);
    part.warped_mask = Image(width, height, 1);
    cv::Mat texture = internal::MatView(part.warped_texture);
    cv::Mat mask = internal::MatView(part.warped_mask);
    visible[index] = cv::Mat::zeros(height, width, CV_8U);
    const Image& source_texture =
        part.recolored_texture.empty() ? component.texture : part.recolored_texture;
    internal::WarpInto(internal::MatView(source_texture), m, roi, &texture);
    internal::WarpInto(internal::MatView(component.mask), m, roi, &mask);
    internal::WarpInto(internal::MatView(component.visible_mask), m, roi, &visible[index]);
    if (roi.area() > 0) {
      cv::Mat a = mask(roi), b = visible[index](roi);
      cv::threshold(a, a, 127, 255, cv::THRESH_BINARY);
      cv::threshold(b, b, 127, 255, cv::THRESH_BINARY);
    }
  }
  const std::vector<int> order = PaintOrder(*composition, boxes, !options.direct);
  composition->paint_order = order;
  for (int index : order) {
    paint(internal::MatView(parts[index].warped_texture), internal::MatView(parts[index].warped_mask),
          boxes[index], parts[index].label);
  }
  for (int index : order) {
    paint(internal::MatView(parts[index].warped_texture), visible[index], boxes[index],
          parts[index].label);
  }
  composition->composite = Image(width, height, 4);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t i = static_cast<size_t>(y) * width + x;
      if (alpha[i] <= 1e-6f) continue;
      std::uint8_t* out = composition->composite.at(x, y);
      for (int c = 0; c < 3; ++c) {
        out[c] = cv::saturate_cast<std::uint8_t>(premultiplied[3 * i + c] / alpha[i]);
      }
      out[3] = cv::saturate_cast<std::uint8_t>(255.0f * alpha[i]);
    }
  }
}

std::vector<double> ContactGapsPx(const Composition& composition) {
  std::vector<double> gaps;
  for (const SlotPair& pair : composition.pairs) {
    const ComposedComponent& a = composition.components[pair.a];
    const ComposedComponent& b = composition.components[pair.b];
    const auto& pa = a.slots[pair.slot_a].warped_contact_points_px;
    const auto& pb = b.slots[pair.slot_b].warped_contact_points_px;
    if (pa.empty() || pb.empty()) continue;
    gaps.push_back((internal::Centroid(pa) + a.translation_px - internal::Centroid(pb) -
                    b.translation_px)
                       .norm());
  }
  return gaps;
}

bool Compose(const ComposeSpec& spec, const ComposeOptions& options, SourceCache* cache,
             Composition* composition) {
  *composition = PrepareComposition(spec, options, cache);
  bool usable = true;
  if (!options.direct) usable = ConjoinProxies(options, composition);
  WarpComponents(options, composition);
  Conjoin2d(options, composition);
  if (options.color) {
    const std::string folder = std::filesystem::path(spec.base_path).parent_path().string();
    const std::unique_ptr<CompatibilityModel> model =
        options.color_options.model_path.empty()
            ? MakeHueTemplateModel(options.color_options)
            : ReadCompatibilityModel(options.color_options.model_path);
    OptimizeColors(options.color_options,
                   cache->Colors(folder.empty() ? "." : folder, composition->category, options),
                   *model, composition);
  }
  Layer(options, composition);
  return usable;
}

std::string EncodeCompositePng(const Image& image) {
  if (image.empty() || image.channels < 1 || image.channels > 4 || image.channels == 2) return {};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return {};
  png_infop info = png_create_info_struct(png);
  std::string bytes;
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return {};
  }
  png_set_write_fn(
      png, &bytes,
      [](png_structp p, png_bytep data, png_size_t size) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), size);
      },
      nullptr);
  png_set_compression_level(png, 1);
  png_set_filter(png, 0, PNG_FILTER_SUB);
  const int type = image.channels == 4   ? PNG_COLOR_TYPE_RGBA
                   : image.channels == 3 ? PNG_COLOR_TYPE_RGB
                                         : PNG_COLOR_TYPE_GRAY;
  png_set_IHDR(png, info, image.width, image.height, 8, type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_bytep> rows(image.height);
  for (int y = 0; y < image.height; ++y) {
    rows[y] = const_cast<png_bytep>(image.pixels.data() +
                                    static_cast<size_t>(y) * image.width * image.channels);
  }
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

}  // namespace viewaware
