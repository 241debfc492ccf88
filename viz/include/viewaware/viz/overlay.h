// 2D overlays on the image plane, drawn with ImDrawList through an ImageView: component
// polygons coloured by type, hexagons (cuboid silhouettes), the annotated coordinate frame,
// projected cuboid edges with hidden edges dashed, points and labels; and 2D picking.
// Inputs are plain geometry (image pixels), so nothing here depends on the scene model.
#pragma once

#include <imgui.h>

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "viewaware/camera.h"
#include "viewaware/geometry.h"
#include "viewaware/viz/image_view.h"

namespace viewaware::viz {

// A stable colour per name (FNV-1a hash into a 12-colour palette), e.g. per component type
// or per energy term. `alpha` in 0..255.
ImU32 ColorForName(const std::string& name, int alpha = 255);

struct OverlayStyle {
  float line_thickness = 2.0f;   // screen pixels
  float fill_alpha = 0.25f;      // polygon fill opacity, 0 = outline only
  float dash_length = 6.0f;      // hidden edges: dash and gap, screen pixels
  float gap_length = 4.0f;
  float point_radius = 3.5f;     // screen pixels
  float arrow_head = 10.0f;      // coordinate-frame arrow heads, screen pixels
  bool show_labels = true;
};

// One component's silhouette, in image pixels.
struct OverlayPolygon {
  Polygon2d polygon;
  std::string type;   // colour key
  std::string label;  // drawn at the centroid when not empty, e.g. "front_leg#2"
};

// Draws the image texture under `view`.
void DrawImage(ImDrawList* draw_list, const ImageView& view, const ImageTexture& texture);

// Polygons in paint order; `highlighted` (or -1) is drawn thicker and brighter.
void DrawComponentPolygons(ImDrawList* draw_list, const ImageView& view,
                           const std::vector<OverlayPolygon>& polygons,
                           const OverlayStyle& style, int highlighted = -1);

// A closed outline with its vertices marked (e.g. a hexagon silhouette).
void DrawHexagon(ImDrawList* draw_list, const ImageView& view, const Polygon2d& hexagon,
                 ImU32 color, const OverlayStyle& style);

// The coordinate frame: axis arrows from `origin` to each `axis_tips[i]` (x red, y green,
// z blue), labelled "x", "y", "z", and the origin marked.
void DrawCoordinateFrame(ImDrawList* draw_list, const ImageView& view,
                         const Eigen::Vector2d& origin,
                         const std::array<Eigen::Vector2d, 3>& axis_tips,
                         const OverlayStyle& style);

// A dashed line segment in screen pixels.
void DrawDashedLine(ImDrawList* draw_list, const ImVec2& from, const ImVec2& to, ImU32 color,
                    float thickness, float dash, float gap);

// Which of the 12 edges of Cuboid::Edges() are hidden from `camera`: an edge is visible
// when one of its two faces faces the camera centre, hidden otherwise.
std::array<bool, 12> HiddenCuboidEdges(const Camera& camera, const Cuboid& cuboid);

// The cuboid's edges projected through `camera`: visible solid, hidden dashed. Edges with
// an end behind the camera are clipped at depth `near`.
void DrawProjectedCuboid(ImDrawList* draw_list, const ImageView& view, const Camera& camera,
                         const Cuboid& cuboid, ImU32 color, const OverlayStyle& style,
                         double near = 1e-3);

void DrawPoints(ImDrawList* draw_list, const ImageView& view,
                const std::vector<Eigen::Vector2d>& points_in_image, ImU32 color,
                const OverlayStyle& style);
// Text with a dark backdrop, its top-left at the image point.
void DrawLabel(ImDrawList* draw_list, const ImageView& view, const Eigen::Vector2d& at_in_image,
               const std::string& text, ImU32 color);

// The top-most polygon (last in paint order) containing the image point, or -1.
int PickPolygon(const std::vector<OverlayPolygon>& polygons,
                const Eigen::Vector2d& pixel_in_image);

}  // namespace viewaware::viz
