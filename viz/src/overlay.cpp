#include "viewaware/viz/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace viewaware::viz {

namespace {

ImVec2 ToIm(const Eigen::Vector2d& p) {
  return ImVec2(static_cast<float>(p.x()), static_cast<float>(p.y()));
}

ImU32 WithAlpha(ImU32 color, float alpha) {
  const int a = static_cast<int>(std::lround(std::clamp(alpha, 0.0f, 1.0f) * 255.0f));
  return (color & ~IM_COL32_A_MASK) | (static_cast<ImU32>(a) << IM_COL32_A_SHIFT);
}

Eigen::Vector2d Centroid(const Polygon2d& polygon) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& p : polygon) sum += p;
  return polygon.empty() ? sum : Eigen::Vector2d(sum / static_cast<double>(polygon.size()));
}

void DrawArrow(ImDrawList* draw_list, const ImVec2& from, const ImVec2& to, ImU32 color,
               float thickness, float head) {
  draw_list->AddLine(from, to, color, thickness);
  const float dx = to.x - from.x, dy = to.y - from.y;
  const float length = std::sqrt(dx * dx + dy * dy);
  if (length < 1e-3f) return;
  const float ux = dx / length, uy = dy / length;
  const ImVec2 base(to.x - ux * head, to.y - uy * head);
  const ImVec2 left(base.x - uy * head * 0.45f, base.y + ux * head * 0.45f);
  const ImVec2 right(base.x + uy * head * 0.45f, base.y - ux * head * 0.45f);
  draw_list->AddTriangleFilled(to, left, right, color);
}

}  // namespace

ImU32 ColorForName(const std::string& name, int alpha) {
  // A qualitative palette (Tableau 10 plus two), indexed by FNV-1a of the name.
  static constexpr std::uint8_t kPalette[12][3] = {
      {78, 121, 167}, {242, 142, 43}, {225, 87, 89},  {118, 183, 178},
      {89, 161, 79},  {237, 201, 72}, {176, 122, 161}, {255, 157, 167},
      {156, 117, 95}, {186, 176, 172}, {31, 190, 207}, {140, 86, 200}};
  std::uint32_t hash = 2166136261u;
  for (unsigned char c : name) {
    hash ^= c;
    hash *= 16777619u;
  }
  const auto& rgb = kPalette[hash % 12];
  return IM_COL32(rgb[0], rgb[1], rgb[2], std::clamp(alpha, 0, 255));
}

ImU32 AxisColor(int axis, AxisTone tone) {
  // [tone][axis] = r, g, b, a.
  static constexpr std::uint8_t kPalette[3][3][4] = {
      {{230, 40, 40, 255}, {40, 200, 60, 255}, {50, 100, 255, 255}},
      {{255, 90, 90, 200}, {90, 230, 90, 200}, {110, 150, 255, 200}},
      {{255, 120, 120, 220}, {120, 255, 120, 220}, {120, 160, 255, 220}}};
  const auto& c = kPalette[static_cast<int>(tone)][std::clamp(axis, 0, 2)];
  return IM_COL32(c[0], c[1], c[2], c[3]);
}

bool ImagePanel(const char* id, const ImageTexture& texture, const ImVec2& size,
                ImageViewState* state, Eigen::Vector2d* mouse_in_image) {
  const ImVec2 available = ImGui::GetContentRegionAvail();
  const ImVec2 extent(size.x > 0.0f ? size.x : std::max(16.0f, available.x),
                      size.y > 0.0f ? size.y : std::max(16.0f, available.y));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(id, extent,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  state->Follow(texture.width(), texture.height(), {origin.x, origin.y}, {extent.x, extent.y});
  const ImGuiIO& io = ImGui::GetIO();
  const bool hovered = ImGui::IsItemHovered();
  const Eigen::Vector2d mouse(io.MousePos.x, io.MousePos.y);
  if (hovered && io.MouseWheel != 0.0f) {
    state->ZoomAt(mouse, std::pow(1.15, static_cast<double>(io.MouseWheel)));
  }
  if (ImGui::IsItemActive() && (ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
                                ImGui::IsMouseDragging(ImGuiMouseButton_Right))) {
    state->Pan({io.MouseDelta.x, io.MouseDelta.y});
  }
  ImDrawList* draw_list = ImGui::GetWindowDrawList();
  draw_list->PushClipRect(origin, ImVec2(origin.x + extent.x, origin.y + extent.y), true);
  DrawImage(draw_list, state->view, texture);
  draw_list->PopClipRect();
  if (mouse_in_image != nullptr) *mouse_in_image = state->view.ImageFromScreen(mouse);
  return hovered;
}

void DrawImage(ImDrawList* draw_list, const ImageView& view, const ImageTexture& texture) {
  const ImVec2 top_left = ToIm(view.ScreenFromImage(Eigen::Vector2d::Zero()));
  const ImVec2 bottom_right =
      ToIm(view.ScreenFromImage(Eigen::Vector2d(texture.width(), texture.height())));
  draw_list->AddImage(texture.imgui_id(), top_left, bottom_right);
}

namespace {

double Cross(const ImVec2& o, const ImVec2& a, const ImVec2& b) {
  return static_cast<double>(a.x - o.x) * (b.y - o.y) - static_cast<double>(a.y - o.y) * (b.x - o.x);
}

bool InTriangle(const ImVec2& p, const ImVec2& a, const ImVec2& b, const ImVec2& c, double sign) {
  return sign * Cross(a, b, p) >= 0.0 && sign * Cross(b, c, p) >= 0.0 && sign * Cross(c, a, p) >= 0.0;
}

// Whether the corner at ring[i] is an ear: convex (turning as the polygon does) with no other
// vertex inside its triangle.
bool IsEar(const std::vector<ImVec2>& polygon, const std::vector<int>& ring, size_t i, double sign) {
  const size_t n = ring.size();
  const ImVec2& a = polygon[ring[(i + n - 1) % n]];
  const ImVec2& b = polygon[ring[i]];
  const ImVec2& c = polygon[ring[(i + 1) % n]];
  if (sign * Cross(a, b, c) <= 0.0) return false;
  for (size_t k = 0; k < n; ++k) {
    if (k == i || k == (i + 1) % n || k == (i + n - 1) % n) continue;
    if (InTriangle(polygon[ring[k]], a, b, c, sign)) return false;
  }
  return true;
}

}  // namespace

std::vector<std::array<int, 3>> TriangulatePolygon(const std::vector<ImVec2>& polygon) {
  std::vector<std::array<int, 3>> triangles;
  const int n = static_cast<int>(polygon.size());
  if (n < 3) return triangles;
  double area = 0.0;
  for (int i = 0; i < n; ++i) area += Cross(ImVec2(0, 0), polygon[i], polygon[(i + 1) % n]);
  const double sign = area >= 0.0 ? 1.0 : -1.0;
  std::vector<int> ring(n);
  for (int i = 0; i < n; ++i) ring[i] = i;
  while (ring.size() > 3) {
    bool clipped = false;
    for (size_t i = 0; i < ring.size(); ++i) {
      if (!IsEar(polygon, ring, i, sign)) continue;
      const size_t m = ring.size();
      triangles.push_back({ring[(i + m - 1) % m], ring[i], ring[(i + 1) % m]});
      ring.erase(ring.begin() + static_cast<long>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // self-intersecting: the rest as a fan
  }
  for (size_t i = 1; i + 1 < ring.size(); ++i) triangles.push_back({ring[0], ring[i], ring[i + 1]});
  return triangles;
}

void DrawComponentPolygons(ImDrawList* draw_list, const ImageView& view,
                           const std::vector<OverlayPolygon>& polygons,
                           const OverlayStyle& style, int highlighted) {
  for (size_t i = 0; i < polygons.size(); ++i) {
    const OverlayPolygon& item = polygons[i];
    if (item.polygon.size() < 2) continue;
    const bool hot = static_cast<int>(i) == highlighted;
    const ImU32 color = ColorForName(item.type);
    std::vector<ImVec2> points;
    points.reserve(item.polygon.size());
    for (const auto& p : item.polygon) points.push_back(ToIm(view.ScreenFromImage(p)));
    if (style.fill_alpha > 0.0f) {
      // AddConvexPolyFilled handles convex shapes only; fill concave ones by ear clipping
      // (exact_fill), or as a fan of triangles from the centroid, which is right for
      // star-shaped silhouettes.
      const ImU32 fill = WithAlpha(color, hot ? std::min(1.0f, 2.0f * style.fill_alpha)
                                              : style.fill_alpha);
      if (style.exact_fill) {
        for (const std::array<int, 3>& t : TriangulatePolygon(points)) {
          draw_list->AddTriangleFilled(points[t[0]], points[t[1]], points[t[2]], fill);
        }
      } else {
        const ImVec2 centre = ToIm(view.ScreenFromImage(Centroid(item.polygon)));
        for (size_t k = 0; k < points.size(); ++k) {
          draw_list->AddTriangleFilled(centre, points[k], points[(k + 1) % points.size()], fill);
        }
      }
    }
    draw_list->AddPolyline(points.data(), static_cast<int>(points.size()), color,
                           ImDrawFlags_Closed,
                           hot ? 2.0f * style.line_thickness : style.line_thickness);
    if (style.show_labels && !item.label.empty()) {
      const Eigen::Vector2d centre = Centroid(item.polygon);
      DrawLabel(draw_list, view, centre, item.label, IM_COL32(255, 255, 255, 255), true);
    }
  }
}

void DrawHexagon(ImDrawList* draw_list, const ImageView& view, const Polygon2d& hexagon,
                 ImU32 color, const OverlayStyle& style) {
  std::vector<ImVec2> points;
  for (const auto& p : hexagon) points.push_back(ToIm(view.ScreenFromImage(p)));
  draw_list->AddPolyline(points.data(), static_cast<int>(points.size()), color,
                         ImDrawFlags_Closed, style.line_thickness);
  for (const ImVec2& p : points) draw_list->AddCircleFilled(p, style.point_radius, color, 12);
}

void DrawCoordinateFrame(ImDrawList* draw_list, const ImageView& view,
                         const Eigen::Vector2d& origin,
                         const std::array<Eigen::Vector2d, 3>& axis_tips,
                         const OverlayStyle& style) {
  static constexpr const char* kAxisNames[3] = {"x", "y", "z"};
  const ImVec2 o = ToIm(view.ScreenFromImage(origin));
  for (int axis = 0; axis < 3; ++axis) {
    const ImVec2 tip = ToIm(view.ScreenFromImage(axis_tips[axis]));
    DrawArrow(draw_list, o, tip, AxisColor(axis), style.line_thickness + 1.0f, style.arrow_head);
    draw_list->AddText(ImVec2(tip.x + 4.0f, tip.y - 14.0f), AxisColor(axis), kAxisNames[axis]);
  }
  draw_list->AddCircleFilled(o, style.point_radius + 1.5f, IM_COL32(255, 255, 255, 255), 16);
  draw_list->AddCircle(o, style.point_radius + 1.5f, IM_COL32(0, 0, 0, 255), 16, 1.0f);
}

void DrawDashedLine(ImDrawList* draw_list, const ImVec2& from, const ImVec2& to, ImU32 color,
                    float thickness, float dash, float gap) {
  const float dx = to.x - from.x, dy = to.y - from.y;
  const float length = std::sqrt(dx * dx + dy * dy);
  if (length < 1e-3f) return;
  const float period = std::max(1.0f, dash + gap);
  for (float s = 0.0f; s < length; s += period) {
    const float e = std::min(length, s + dash);
    draw_list->AddLine(ImVec2(from.x + dx * s / length, from.y + dy * s / length),
                       ImVec2(from.x + dx * e / length, from.y + dy * e / length), color,
                       thickness);
  }
}

std::array<bool, 12> HiddenCuboidEdges(const Camera& camera, const Cuboid& cuboid) {
  // Faces: axis a, side s (0 = min, 1 = max). A face faces the camera when the camera
  // centre lies on its outer side.
  const Eigen::Vector3d eye = camera.camera_center_in_world();
  bool front[3][2];
  for (int a = 0; a < 3; ++a) {
    front[a][0] = eye[a] < cuboid.min_corner()[a];
    front[a][1] = eye[a] > cuboid.max_corner()[a];
  }
  std::array<bool, 12> hidden{};
  const auto& edges = Cuboid::Edges();
  for (int e = 0; e < 12; ++e) {
    const int i = edges[e][0], j = edges[e][1];
    // The two axes along which both corners agree name the edge's two faces.
    bool visible = false;
    for (int a = 0; a < 3; ++a) {
      const int bi = (i >> a) & 1, bj = (j >> a) & 1;
      if (bi == bj && front[a][bi]) visible = true;
    }
    hidden[e] = !visible;
  }
  return hidden;
}

void DrawProjectedCuboid(ImDrawList* draw_list, const ImageView& view, const Camera& camera,
                         const Cuboid& cuboid, ImU32 color, const OverlayStyle& style,
                         double near) {
  const auto corners = cuboid.Corners();
  const auto hidden = HiddenCuboidEdges(camera, cuboid);
  const auto& edges = Cuboid::Edges();
  for (int e = 0; e < 12; ++e) {
    Eigen::Vector3d a = corners[edges[e][0]], b = corners[edges[e][1]];
    const double da = camera.Depth(a), db = camera.Depth(b);
    if (da < near && db < near) continue;
    if (da < near) a = a + (b - a) * ((near - da) / (db - da));
    if (db < near) b = b + (a - b) * ((near - db) / (da - db));
    const ImVec2 pa = ToIm(view.ScreenFromImage(camera.Project(a)));
    const ImVec2 pb = ToIm(view.ScreenFromImage(camera.Project(b)));
    if (hidden[e]) {
      DrawDashedLine(draw_list, pa, pb, WithAlpha(color, 0.8f), 0.75f * style.line_thickness,
                     style.dash_length, style.gap_length);
    } else {
      draw_list->AddLine(pa, pb, color, style.line_thickness);
    }
  }
}

void DrawPoints(ImDrawList* draw_list, const ImageView& view,
                const std::vector<Eigen::Vector2d>& points_in_image, ImU32 color,
                const OverlayStyle& style) {
  for (const auto& p : points_in_image) {
    const ImVec2 s = ToIm(view.ScreenFromImage(p));
    draw_list->AddCircleFilled(s, style.point_radius, color, 12);
    draw_list->AddCircle(s, style.point_radius, IM_COL32(0, 0, 0, 200), 12, 1.0f);
  }
}

void DrawLabel(ImDrawList* draw_list, const ImageView& view, const Eigen::Vector2d& at_in_image,
               const std::string& text, ImU32 color, bool centered) {
  const ImVec2 at = ToIm(view.ScreenFromImage(at_in_image));
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  const ImVec2 top_left = centered ? ImVec2(std::floor(at.x - 0.5f * size.x),
                                            std::floor(at.y - 0.5f * size.y))
                                   : ImVec2(std::floor(at.x), std::floor(at.y));
  draw_list->AddRectFilled(ImVec2(top_left.x - 2, top_left.y - 1),
                           ImVec2(top_left.x + size.x + 2, top_left.y + size.y + 1),
                           IM_COL32(0, 0, 0, 160), 2.0f);
  draw_list->AddText(top_left, color, text.c_str());
}

int PickPolygon(const std::vector<OverlayPolygon>& polygons,
                const Eigen::Vector2d& pixel_in_image) {
  for (int i = static_cast<int>(polygons.size()) - 1; i >= 0; --i) {
    if (polygons[i].polygon.size() >= 3 && PolygonContains(polygons[i].polygon, pixel_in_image)) {
      return i;
    }
  }
  return -1;
}

}  // namespace viewaware::viz
