// Test fixtures for viz: a chair made of hand-placed cuboids (seat, back, four legs) seen by
// a fixed Camera, its synthetic photograph, and an offscreen rig (context + ImGui) that
// renders a few deterministic frames and captures the last one.
#pragma once

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <imgui.h>

#include "viewaware/camera.h"
#include "viewaware/geometry.h"
#include "viewaware/image.h"
#include "viewaware/viz/capture.h"
#include "viewaware/viz/imgui_frame.h"
#include "viewaware/viz/overlay.h"
#include "viewaware/viz/render_context.h"
#include "viewaware/viz/scene3d.h"

namespace viewaware::viz::testing {

struct ChairPart {
  std::string type;
  int instance = 1;
  Cuboid cuboid;
  std::string name() const { return type + "#" + std::to_string(instance); }
};

inline Cuboid Box(double cx, double cy, double cz, double sx, double sy, double sz) {
  Cuboid c;
  c.center = {cx, cy, cz};
  c.size = {sx, sy, sz};
  return c;
}

// Seat at 0.45 high, back at +y, legs at the corners; z up, footprint centred at the origin.
inline std::vector<ChairPart> MakeChair() {
  std::vector<ChairPart> parts;
  int leg = 0;
  for (double y : {-0.19, 0.19}) {
    for (double x : {-0.205, 0.205}) {
      parts.push_back({y < 0 ? "front_leg" : "back_leg", (leg++ % 2) + 1,
                       Box(x, y, 0.2125, 0.05, 0.05, 0.425)});
    }
  }
  parts.push_back({"seat", 1, Box(0.0, 0.0, 0.45, 0.48, 0.46, 0.05)});
  parts.push_back({"back", 1, Box(0.0, 0.205, 0.75, 0.48, 0.05, 0.55)});
  return parts;
}

inline Camera ChairCamera() {
  return LookAtCamera({1.3, -2.0, 1.35}, {0.0, 0.0, 0.45}, 820.0, 640, 480);
}

inline Polygon2d ConvexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  Polygon2d hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

// The part's silhouette: the hull of its projected corners (a hexagon, usually).
inline Polygon2d Silhouette(const Camera& camera, const Cuboid& cuboid) {
  std::vector<Eigen::Vector2d> projected;
  for (const auto& corner : cuboid.Corners()) projected.push_back(camera.Project(corner));
  return ConvexHull(projected);
}

// Parts in paint order (far to near), each with its silhouette.
inline std::vector<OverlayPolygon> ChairPolygons(const Camera& camera,
                                                 std::vector<ChairPart>* ordered) {
  std::vector<ChairPart> parts = MakeChair();
  std::stable_sort(parts.begin(), parts.end(), [&](const ChairPart& a, const ChairPart& b) {
    return camera.Depth(a.cuboid.center) > camera.Depth(b.cuboid.center);
  });
  std::vector<OverlayPolygon> polygons;
  for (const auto& part : parts) {
    polygons.push_back({Silhouette(camera, part.cuboid), part.type, part.name()});
  }
  if (ordered) *ordered = parts;
  return polygons;
}

// A synthetic photograph: a gradient with each silhouette filled in paint order.
inline Image ChairPhoto(const Camera& camera) {
  Image image(camera.width, camera.height, 3);
  const auto polygons = ChairPolygons(camera, nullptr);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      std::uint8_t* p = image.at(x, y);
      const int shade = 200 - 80 * y / image.height;
      p[0] = static_cast<std::uint8_t>(shade);
      p[1] = static_cast<std::uint8_t>(shade - 10);
      p[2] = static_cast<std::uint8_t>(shade - 25);
      const Eigen::Vector2d centre(x + 0.5, y + 0.5);
      for (size_t i = 0; i < polygons.size(); ++i) {
        if (!PolygonContains(polygons[i].polygon, centre)) continue;
        const int tone = polygons[i].type == "seat" ? 120 : polygons[i].type == "back" ? 95 : 70;
        p[0] = static_cast<std::uint8_t>(tone + 40);
        p[1] = static_cast<std::uint8_t>(tone + 10);
        p[2] = static_cast<std::uint8_t>(tone - 20);
      }
    }
  }
  return image;
}

// The chair as a 3D scene: current cuboids solid, initial ones ghosted, slots, contacts,
// links, the symmetry plane, the source camera and its photograph.
inline Scene3d ChairScene(const Camera& camera, const Image* photo) {
  Scene3d scene;
  const auto parts = MakeChair();
  const Eigen::Vector3d seat = parts[4].cuboid.center;
  for (const auto& part : parts) {
    scene.cuboids.push_back({part.cuboid, ColorForName(part.type), CuboidStyle::kSolidWireframe});
  }
  for (const auto& part : parts) {
    Cuboid initial = part.cuboid;
    initial.center += Eigen::Vector3d(0.03, -0.04, 0.05);
    initial.size *= 1.15;
    scene.cuboids.push_back({initial, ColorForName(part.type), CuboidStyle::kGhost});
  }
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d top = parts[i].cuboid.center + Eigen::Vector3d(0, 0, 0.2125);
    scene.slots.push_back(Box(top.x(), top.y(), top.z() + 0.0125, 0.06, 0.06, 0.025));
    scene.contacts.push_back(top + Eigen::Vector3d(0, 0, 0.027));
    scene.links.push_back({parts[i].cuboid.center, seat, LinkKind::kOn});
  }
  scene.links.push_back({parts[5].cuboid.center, seat, LinkKind::kOn});
  scene.links.push_back({parts[0].cuboid.center, parts[1].cuboid.center, LinkKind::kSymmetry});
  scene.links.push_back({parts[2].cuboid.center, parts[3].cuboid.center, LinkKind::kSymmetry});
  scene.links.push_back({parts[0].cuboid.center, parts[2].cuboid.center, LinkKind::kSide});
  scene.symmetry_plane = Plane::kYZ;
  scene.source_camera = camera;
  scene.source_image = photo;
  return scene;
}

inline OrbitCamera ChairOrbit() {
  OrbitCamera orbit;
  orbit.target = {0.65, -0.95, 0.45};
  orbit.distance = 3.9;
  orbit.yaw_deg = -112.0;
  orbit.pitch_deg = 30.0;
  return orbit;
}

// An offscreen context with ImGui, LP_NUM_THREADS pinned before the context exists.
struct Rig {
  std::unique_ptr<RenderContext> context;
  std::unique_ptr<ImGuiFrame> imgui;

  bool Open(const std::string& name, int width, int height, std::string* why) {
    setenv("LP_NUM_THREADS", "2", 1);
    ContextOptions options;
    options.width = width;
    options.height = height;
    options.visible = false;
    options.vsync = false;
    context = CreateRenderContext(name, options, why);
    if (!context) return false;
    imgui = std::make_unique<ImGuiFrame>(context.get());
    return true;
  }

  // Renders `frames` frames with `draw` inside a borderless full-size window; the last
  // frame is captured (before EndFrame, so a window's back buffer is still there).
  Image RenderWindow(int frames, const InputState& input, const std::function<void()>& draw) {
    const float clear[4] = {0.08f, 0.08f, 0.09f, 1.0f};
    Image captured;
    for (int f = 0; f < frames; ++f) {
      context->BeginFrame(clear);
      imgui->BeginFrame(context->width(), context->height(), input);
      ImGui::SetNextWindowPos(ImVec2(0, 0));
      ImGui::SetNextWindowSize(ImVec2(static_cast<float>(context->width()),
                                      static_cast<float>(context->height())));
      ImGui::Begin("snapshot", nullptr,
                   ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                       ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoScrollWithMouse);
      draw();
      ImGui::End();
      imgui->EndFrame();
      if (f + 1 == frames) captured = context->Capture();
      context->EndFrame();
    }
    return captured;
  }

#ifdef VIEWAWARE_TEST_OUTPUT_DIR
  SnapshotOptions Snapshot(bool allow_update) {
    SnapshotOptions options;
    options.golden_dir = std::string(VIEWAWARE_SOURCE_DIR) + "/captures";
    options.output_dir = VIEWAWARE_TEST_OUTPUT_DIR;
    options.renderer = std::string(ToString(context->kind())) + ": " + context->RendererString();
    options.allow_update = allow_update;
    return options;
  }
#endif
};

}  // namespace viewaware::viz::testing
