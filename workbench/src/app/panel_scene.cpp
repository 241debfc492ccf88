// The 3D view: the cuboids of the current iteration, constraint links between them, the
// symmetry plane and the source camera's frustum with its image.
#include <imgui.h>

#include <algorithm>

#include "app/panels.h"
#include "app/session.h"
#include "viewaware/viz/overlay.h"

namespace viewaware::app {
namespace {

void DrawSceneToolbar(AppState* state) {
  if (ImGui::SmallButton("Fit view (F)")) state->fit_scene_view = true;
  ImGui::SameLine();
  if (ImGui::SmallButton("Reset view")) state->reset_scene_view = true;
}

// Frames the scene when asked (on open, F, Reset view) and once it has bounds: the camera
// starts outside the object, whatever its size.
void FrameScene(AppState* state, const viz::Scene3d& scene, double aspect) {
  if (!state->fit_scene_view && !state->reset_scene_view) return;
  const Eigen::AlignedBox3d bounds = viz::SceneBounds(scene);
  const bool framed = state->reset_scene_view ? state->orbit.ResetView(bounds, aspect)
                                              : state->orbit.FitView(bounds, aspect);
  if (framed) state->fit_scene_view = state->reset_scene_view = false;
}

}  // namespace

void DrawScenePanel(AppState* state, GpuResources* gpu) {
  if (const auto view = state->active().stage->scene_view) return view(state, gpu);
  viz::Scene3d scene;
  std::vector<Cuboid> cuboids;
  const StageSlot* source = CuboidSource(*state, &cuboids);
  const std::vector<std::string> names = ComponentNames(*state);
  const std::vector<int> highlighted = HighlightedComponents(*state);
  for (size_t i = 0; i < cuboids.size(); ++i) {
    const std::string type = i < names.size() ? names[i].substr(0, names[i].find('#')) : "";
    const bool lit = std::find(highlighted.begin(), highlighted.end(), static_cast<int>(i)) !=
                     highlighted.end();
    viz::SceneCuboid cuboid;
    cuboid.cuboid = cuboids[i];
    cuboid.color = lit ? IM_COL32(255, 255, 255, 255) : viz::ColorForName(type);
    cuboid.style = !highlighted.empty() && !lit ? viz::CuboidStyle::kGhost
                                                : viz::CuboidStyle::kSolidWireframe;
    scene.cuboids.push_back(cuboid);
  }
  // Links: the pairwise residual blocks of the stage that gave the cuboids.
  const std::vector<ResidualBlockInfo> none;
  for (const ResidualBlockInfo& block : source ? source->trace.header.residual_blocks : none) {
    if (block.components.size() != 2) continue;
    viz::LinkKind kind;
    if (!viz::LinkKindFromString(block.constraint, &kind)) continue;
    const auto a = std::find(names.begin(), names.end(), block.components[0]);
    const auto b = std::find(names.begin(), names.end(), block.components[1]);
    const size_t ia = a - names.begin(), ib = b - names.begin();
    if (ia >= cuboids.size() || ib >= cuboids.size()) continue;
    scene.links.push_back({cuboids[ia].center, cuboids[ib].center, kind});
    if (kind == viz::LinkKind::kSymmetry) scene.symmetry_plane = Plane::kYZ;
  }
  if (state->camera) scene.source_camera = state->camera;
  if (state->object && state->camera) {
    scene.source_image = &state->object->image;
    scene.source_image_id = state->object_id;
  }
  DrawSceneToolbar(state);
  const ImVec2 size = ImGui::GetContentRegionAvail();
  FrameScene(state, scene, size.x / std::max(1.0f, size.y));
  const int hovered = viz::Scene3dWidget("scene", &gpu->scene, scene, &state->orbit, ImVec2(-1, -1));
  if (hovered >= 0 && static_cast<size_t>(hovered) < names.size()) {
    state->hovered_component = hovered;
    ImGui::SetTooltip("%s", names[hovered].c_str());
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) state->selected_component = hovered;
  }
}

}  // namespace viewaware::app
