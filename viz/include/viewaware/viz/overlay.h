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

// The axis palette (x red, y green, z blue): the one set of axis colours of every frame drawn
// on the image, in three tones of each axis's hue. The workbench's goldens show all three.
enum class AxisTone {
  kAnnotated,   // the annotated frame's arrows (DrawCoordinateFrame), opaque:
                // (230, 40, 40) (40, 200, 60) (50, 100, 255)
  kCue,         // the focal cues beside it (parallel lines, circle arcs), alpha 200:
                // (255, 90, 90) (90, 230, 90) (110, 150, 255)
  kCalibrated,  // the calibrated camera's dashed axes over it, alpha 220:
                // (255, 120, 120) (120, 255, 120) (120, 160, 255)
};
ImU32 AxisColor(int axis, AxisTone tone = AxisTone::kAnnotated);  // axis 0..2

struct OverlayStyle {
  float line_thickness = 2.0f;   // screen pixels
  float fill_alpha = 0.25f;      // polygon fill opacity, 0 = outline only
  float dash_length = 6.0f;      // hidden edges: dash and gap, screen pixels
  float gap_length = 4.0f;
  float point_radius = 3.5f;     // screen pixels
  float arrow_head = 10.0f;      // coordinate-frame arrow heads, screen pixels
  bool show_labels = true;
  // Fill concave polygons exactly (ear clipping); false: a fan from the centroid, right for
  // star-shaped silhouettes only (what the goldens were drawn with).
  bool exact_fill = false;
};

// One component's silhouette, in image pixels.
struct OverlayPolygon {
  Polygon2d polygon;
  std::string type;   // colour key
  std::string label;  // drawn at the centroid when not empty, e.g. "front_leg#2"
};

// An interactive image panel of `size` (-1: the available extent): fits the image every
// frame until the user zooms or pans (state->zoomed), wheel zooms about the mouse and left/right drag pans.
// Draws the image; overlays drawn afterwards through state->view stay registered. Returns
// true while hovered; `mouse_in_image` (may be null) receives the mouse in image pixels.
bool ImagePanel(const char* id, const ImageTexture& texture, const ImVec2& size,
                ImageViewState* state, Eigen::Vector2d* mouse_in_image = nullptr);

// Draws the image texture under `view`.
void DrawImage(ImDrawList* draw_list, const ImageView& view, const ImageTexture& texture);

// Polygons in paint order; `highlighted` (or -1) is drawn thicker and brighter.
void DrawComponentPolygons(ImDrawList* draw_list, const ImageView& view,
                           const std::vector<OverlayPolygon>& polygons,
                           const OverlayStyle& style, int highlighted = -1);

// The triangles (index triples into `polygon`) of a simple polygon by ear clipping, either
// orientation; a self-intersecting one gets what can be clipped, then a fan of the rest.
std::vector<std::array<int, 3>> TriangulatePolygon(const std::vector<ImVec2>& polygon);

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
// Text with a dark backdrop, its top-left (or its centre) at the image point.
void DrawLabel(ImDrawList* draw_list, const ImageView& view, const Eigen::Vector2d& at_in_image,
               const std::string& text, ImU32 color, bool centered = false);

// The top-most polygon (last in paint order) containing the image point, or -1.
int PickPolygon(const std::vector<OverlayPolygon>& polygons,
                const Eigen::Vector2d& pixel_in_image);

}  // namespace viewaware::viz
