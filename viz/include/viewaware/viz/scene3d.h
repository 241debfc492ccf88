// The 3D view: cuboid proxies, slots, contact points, constraint links, the symmetry plane
// and the source camera's frustum with its image as a billboard, rendered with GL into a
// framebuffer-object texture (shown in an ImGui window, or captured alone), seen through an
// orbit camera. World frame as in DESIGN.md: z up, ground z = 0.
#pragma once

#include <imgui.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "viewaware/camera.h"
#include "viewaware/geometry.h"
#include "viewaware/image.h"

namespace viewaware::viz {

// Looks at `target` from `distance`, at azimuth `yaw_deg` about +z (0 = from +x) and
// elevation `pitch_deg` above the ground plane.
struct OrbitCamera {
  Eigen::Vector3d target = Eigen::Vector3d(0.0, 0.0, 0.5);  // world units
  double distance = 3.0;      // world units, > 0
  double yaw_deg = 35.0;      // degrees
  double pitch_deg = 25.0;    // degrees, clamped to (-89, 89)
  double fov_y_deg = 40.0;    // vertical field of view, degrees
  double near_clip = 0.01;    // world units
  double far_clip = 100.0;

  Eigen::Vector3d eye() const;
  // Where the 3D view draws a world point on a width x height viewport, in pixels (y down,
  // camera.h's convention), and the world ray through a pixel (origin = eye). The matrices
  // behind both are the renderer's (GLM, src/gl_camera.h).
  Eigen::Vector2d PixelFromWorld(const Eigen::Vector3d& point_in_world, int width,
                                 int height) const;
  Eigen::Vector3d RayDirection(const Eigen::Vector2d& pixel, int width, int height) const;

  void Orbit(double dx_px, double dy_px);                    // 0.4 degree per pixel
  void Pan(double dx_px, double dy_px, int viewport_height);  // moves the target
  void Zoom(double wheel_steps);                             // 10% of the distance a step

  // Looks at the centre of `box` from just far enough that all of it is inside a viewport
  // of `aspect` (width / height), `margin` of the narrower half-angle to spare; keeps yaw,
  // pitch and the field of view, and sets the clip planes from the distance. False, and
  // nothing changed, for an empty or non-finite box, one larger than 1e9 (a diverged solve's:
  // the distance would overflow), or a non-positive aspect.
  bool FitView(const Eigen::AlignedBox3d& box, double aspect, double margin = 0.1);
  // The reset-view action: the default yaw and pitch, then FitView.
  bool ResetView(const Eigen::AlignedBox3d& box, double aspect);
};
nlohmann::json ToJson(const OrbitCamera& camera);
// Missing fields keep their defaults; a wrong type sets `why` ("orbit_camera.distance: ...").
bool OrbitCameraFromJson(const nlohmann::json& json, OrbitCamera* camera, std::string* why);

enum class CuboidStyle { kSolid, kWireframe, kSolidWireframe, kGhost };
const char* ToString(CuboidStyle style);  // "solid", "wireframe", "solid_wireframe", "ghost"
bool CuboidStyleFromString(const std::string& name, CuboidStyle* style);

enum class LinkKind { kOn, kSide, kSymmetry };
const char* ToString(LinkKind kind);  // "On", "Side", "Symmetry" (the category spec's names)
bool LinkKindFromString(const std::string& name, LinkKind* kind);

struct SceneCuboid {
  Cuboid cuboid;
  ImU32 color = IM_COL32(200, 200, 200, 255);
  CuboidStyle style = CuboidStyle::kSolidWireframe;
};

struct Scene3d {
  std::vector<SceneCuboid> cuboids;          // pickable, by index
  std::vector<Cuboid> slots;                 // small red cuboids
  std::vector<Eigen::Vector3d> contacts;     // discs on the ground-parallel plane
  struct Link {
    Eigen::Vector3d from, to;
    LinkKind kind = LinkKind::kOn;
  };
  std::vector<Link> links;                   // between component centres
  std::optional<Plane> symmetry_plane;       // a translucent quad through the origin
  std::optional<Camera> source_camera;       // its frustum, apex at the camera centre
  const Image* source_image = nullptr;       // billboard at the frustum's far end (not owned)
  // The identity of source_image's pixels: the billboard re-uploads when it changes (an
  // address and a size repeat between images; 0 = key by address and size alone).
  std::uint64_t source_image_id = 0;
};

struct Scene3dOptions {
  float clear_rgba[4] = {0.13f, 0.14f, 0.16f, 1.0f};
  bool show_grid = true;
  double grid_extent = 2.0;         // half size of the ground grid, world units
  double grid_step = 0.1;           // world units
  double frustum_depth = 1.0;       // where the billboard sits, world units along the axis
  double contact_radius = 0.025;    // world units
  double plane_extent = 0.8;        // half size of the symmetry plane quad
  float ghost_alpha = 0.25f;        // opacity of kGhost cuboids
  Eigen::Vector3d light_direction = Eigen::Vector3d(0.4, 0.3, 1.0);  // towards the light
};

// What FitView frames: the corners of the cuboids and slots and the contact points (not the
// source camera, whose frustum may reach far beyond the object). Empty for an empty scene.
Eigen::AlignedBox3d SceneBounds(const Scene3d& scene);

// Renders a Scene3d into its own framebuffer-object texture. Create, use and destroy it
// with the same render context current.
class Scene3dRenderer {
 public:
  Scene3dRenderer();
  ~Scene3dRenderer();
  Scene3dRenderer(const Scene3dRenderer&) = delete;
  Scene3dRenderer& operator=(const Scene3dRenderer&) = delete;

  // Draws into the texture (resized to width x height); restores the previous framebuffer
  // and viewport.
  void Render(const Scene3d& scene, const OrbitCamera& camera, int width, int height,
              const Scene3dOptions& options = {});
  // The scene as the solver's camera sees it: a camera.width x camera.height picture in which
  // a world point X is drawn on the pixel camera.Project(X). The camera's own frustum and
  // photograph (scene.source_camera, scene.source_image) are left out. Clip planes in world
  // units along the optical axis.
  void RenderFromCamera(const Scene3d& scene, const Camera& camera,
                        const Scene3dOptions& options = {}, double near_clip = 0.01,
                        double far_clip = 100.0);
  void* imgui_id() const;  // ImGui::Image(id, size, ImVec2(0, 1), ImVec2(1, 0)): GL is y-up
  Image Capture() const;   // the last render, RGBA, top row first

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The nearest cuboid hit by the ray (ray-box slab test), or -1.
int PickCuboid(const std::vector<SceneCuboid>& cuboids, const Eigen::Vector3d& ray_origin,
               const Eigen::Vector3d& ray_direction);

// An ImGui image widget showing the renderer's texture with orbit (left drag), pan (right or
// middle drag) and zoom (wheel); renders at the available size. Returns the hovered cuboid.
int Scene3dWidget(const char* id, Scene3dRenderer* renderer, const Scene3d& scene,
                  OrbitCamera* camera, const ImVec2& size, const Scene3dOptions& options = {});

}  // namespace viewaware::viz
