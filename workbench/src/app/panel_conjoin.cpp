// The compose stage's panels (stage_conjoin.h): the image view (the composite with the warp
// targets, the slots' 2D contact points and the BFS order with its scrubber; a component's
// reference points in its source beside its targets in the base), the 3D view (conjoined
// proxies, slots as red boxes, contact points, matched points joined, the source proxies
// ghosted), and the inspector tabs "conjoin" (picks, slot-pair bars, s_i and t_i) and
// "colour" (themes, palette, shifted palette, chosen colours, before and after).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/gpu_resources.h"
#include "app/panels.h"
#include "app/session.h"
#include "app/stage_conjoin.h"
#include "app/ui_util.h"
#include "viewaware/labelme.h"
#include "viewaware/viz/overlay.h"
#include "viewaware/viz/plot.h"

namespace viewaware::app {
namespace fs = std::filesystem;
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

const Composition* TheComposition(const AppState& state) {
  const ConjoinOutput* out = DisplayedConjoin(state);
  return out && out->composition ? out->composition.get() : nullptr;
}

// The texture of `image` under `key`, uploaded again when `version` changes.
viz::ImageTexture& KeyedTexture(GpuResources* gpu, const std::string& key, std::uint64_t version,
                                const Image& image) {
  auto& slot = gpu->stage_textures[key];
  if (!slot) slot = std::make_unique<GpuResources::KeyedTexture>();
  if (slot->version != version + 1) {
    slot->texture.Upload(image);
    slot->version = version + 1;
  }
  return slot->texture;
}

ImVec2 Screen(const viz::ImageView& view, const Vector2d& p) {
  const Vector2d s = view.ScreenFromImage(p);
  return ImVec2(static_cast<float>(s.x()), static_cast<float>(s.y()));
}

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

// Text on a dark backdrop, its top-left at `at` (screen pixels).
void Caption(ImDrawList* draw, const ImVec2& at, ImU32 color, const std::string& text) {
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  draw->AddRectFilled(ImVec2(at.x - 3, at.y - 1), ImVec2(at.x + size.x + 3, at.y + size.y + 1),
                      IM_COL32(20, 20, 24, 210));
  draw->AddText(at, color, text.c_str());
}

void CenteredText(const char* text) {
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const ImVec2 size = ImGui::CalcTextSize(text);
  ImGui::SetCursorPos(ImVec2(ImGui::GetCursorPosX() + std::max(0.0f, (avail.x - size.x) / 2),
                             ImGui::GetCursorPosY() + std::max(0.0f, (avail.y - size.y) / 2)));
  ImGui::TextDisabled("%s", text);
}

// Whether the composite is missing; says why in the panel.
bool NoComposition(const AppState& state) {
  if (TheComposition(state) != nullptr) return false;
  const StageSlot& slot = state.slot(kConjoinStage);
  const ConjoinOutput* out = ConjoinResult(state);
  CenteredText(slot.runner.running() ? "composing..."
               : out != nullptr ? "The picks did not compose: the error names the spec's field."
               : InputAvailable(state, StageInputKind::kCompositeSpec)
                   ? "Not composed yet: press Run (or open a compose spec)."
                   : "Open an image of a dataset (or a compose spec) to compose.");
  return true;
}

// ---- The image view.

// The BFS translation of each component with the first `steps` steps applied (-1: all).
std::vector<Vector2d> BfsShifts(const Composition& c, int steps) {
  std::vector<Vector2d> shifts(c.components.size(), Vector2d::Zero());
  for (size_t i = 0; i < c.components.size(); ++i) {
    const int order = c.components[i].bfs_order;
    if (order > 0 && (steps < 0 || order <= steps)) shifts[i] = c.components[i].translation_px;
  }
  return shifts;
}

Vector2d Mean(const std::vector<Vector2d>& points) {
  Vector2d sum = Vector2d::Zero();
  for (const Vector2d& p : points) sum += p;
  return points.empty() ? sum : Vector2d(sum / static_cast<double>(points.size()));
}

std::vector<Vector2d> Shifted(const std::vector<Vector2d>& points, const Vector2d& by) {
  std::vector<Vector2d> out;
  for (const Vector2d& p : points) out.push_back(p + by);
  return out;
}

// The component whose label is under the image point, or -1.
int ComponentAt(const Composition& c, const Vector2d& pixel) {
  const int x = static_cast<int>(std::floor(pixel.x())), y = static_cast<int>(std::floor(pixel.y()));
  if (c.labels.empty() || x < 0 || y < 0 || x >= c.labels.width || y >= c.labels.height) return -1;
  const int label = *c.labels.at(x, y);
  for (size_t i = 0; i < c.components.size(); ++i) {
    if (label > 0 && c.components[i].label == label) return static_cast<int>(i);
  }
  return -1;
}

// Targets, slot points and the BFS order over the composite.
void DrawCompositeOverlays(const ConjoinData& data, const Composition& c, ImDrawList* draw,
                           const viz::ImageView& view) {
  const std::vector<Vector2d> shifts = BfsShifts(c, data.bfs_steps);
  viz::OverlayStyle dots;
  dots.point_radius = 1.5f;
  for (size_t i = 0; i < c.components.size() && data.show_targets; ++i) {
    viz::DrawPoints(draw, view, c.components[i].target_points_px,
                    viz::ColorForName(c.components[i].type, 220), dots);
  }
  viz::OverlayStyle slot_style;
  slot_style.point_radius = 2.5f;
  for (size_t i = 0; i < c.components.size() && data.show_slot_points; ++i) {
    for (const Slot& slot : c.components[i].slots) {
      viz::DrawPoints(draw, view, Shifted(slot.warped_contact_points_px, shifts[i]),
                      viz::ColorForName(c.components[i].type + ">" + slot.partner_type), slot_style);
    }
  }
  if (!data.show_bfs) return;
  const int steps = data.bfs_steps < 0 ? static_cast<int>(c.bfs.size()) : data.bfs_steps;
  // The step just applied: its slot-point centres joined.
  if (steps > 0 && steps <= static_cast<int>(c.bfs.size())) {
    const BfsStep& step = c.bfs[steps - 1];
    const SlotPair& pair = c.pairs[step.pair];
    const auto centre = [&](int part, int slot) -> Vector2d {
      return Mean(c.components[part].slots[slot].warped_contact_points_px) + shifts[part];
    };
    draw->AddLine(Screen(view, centre(pair.a, pair.slot_a)), Screen(view, centre(pair.b, pair.slot_b)),
                  IM_COL32(255, 230, 60, 255), 3.0f);
  }
  for (size_t i = 0; i < c.components.size(); ++i) {
    const ComposedComponent& part = c.components[i];
    if (part.bfs_order < 0 || part.bfs_order > steps) continue;
    Vector2d anchor = Mean(part.target_points_px);
    if (part.target_points_px.empty() && !part.slots.empty()) {
      anchor = Mean(part.slots[0].warped_contact_points_px);
    }
    const Vector2d at = anchor + shifts[i];
    viz::DrawLabel(draw, view, at, std::to_string(part.bfs_order), IM_COL32(255, 230, 60, 255), true);
  }
}

// The box [lo, hi] of an image (with a margin of a tenth) fitted into [min, min + size].
viz::ImageView FitBox(Vector2d lo, Vector2d hi, const ImVec2& min, const ImVec2& size) {
  const Vector2d margin = 0.1 * (hi - lo) + Vector2d::Constant(8.0);
  lo -= margin, hi += margin;
  viz::ImageView view = viz::ImageView::Fit(
      std::max(1, static_cast<int>(std::ceil(hi.x() - lo.x()))),
      std::max(1, static_cast<int>(std::ceil(hi.y() - lo.y()))), Vector2d(min.x, min.y),
      Vector2d(size.x, size.y));
  view.offset -= view.zoom * lo;
  return view;
}

// The image fitted into [min, min + size] around the box of the points (the whole image
// without points); returns its view.
viz::ImageView DrawFitted(ImDrawList* draw, viz::ImageTexture& texture, int width, int height,
                          const std::vector<Vector2d>& points, const ImVec2& min, const ImVec2& size) {
  Vector2d lo(0, 0), hi(width, height);
  if (!points.empty()) {
    lo = hi = points.front();
    for (const Vector2d& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  const viz::ImageView view = FitBox(lo, hi, min, size);
  viz::DrawImage(draw, view, texture);
  return view;
}

// Every silhouette point of the object's components: what the views frame.
std::vector<Vector2d> ObjectPoints(const ImageObject& object) {
  std::vector<Vector2d> points;
  for (const Component& component : object.components) {
    points.insert(points.end(), component.silhouette.begin(), component.silhouette.end());
  }
  return points;
}

std::vector<Vector2d> CompositePoints(const Composition& c) {
  std::vector<Vector2d> points;
  for (const ComposedComponent& part : c.components) {
    points.insert(points.end(), part.target_points_px.begin(), part.target_points_px.end());
  }
  return points;
}

// kWarp: the component's source with its reference points | the composite with its targets,
// every tenth pair joined across.
void DrawWarp(AppState* state, GpuResources* gpu, const Composition& c, ImDrawList* draw,
              const ImVec2& min, const ImVec2& size) {
  const ConjoinData& data = ConjoinState(*state);
  const ComposedComponent& part = c.components[std::clamp(data.warp_component, 0,
                                                           static_cast<int>(c.components.size()) - 1)];
  const ComposeSource& source = *c.sources[part.source];
  const float half = std::floor(size.x / 2.0f) - 2.0f;
  viz::ImageTexture& source_texture =
      KeyedTexture(gpu, "conjoin_source", data.output_version * 64 + part.source, source.object.image);
  draw->PushClipRect(min, ImVec2(min.x + half, min.y + size.y), true);
  const viz::ImageView left =
      DrawFitted(draw, source_texture, source.object.image.width, source.object.image.height,
                 ObjectPoints(source.object), min, ImVec2(half, size.y));
  draw->PopClipRect();
  viz::ImageTexture& composite =
      KeyedTexture(gpu, "conjoin_composite", data.output_version, c.composite);
  const ImVec2 right_min(min.x + half + 4.0f, min.y);
  draw->PushClipRect(right_min, ImVec2(right_min.x + half, min.y + size.y), true);
  const viz::ImageView right = DrawFitted(draw, composite, c.composite.width, c.composite.height,
                                          CompositePoints(c), right_min, ImVec2(half, size.y));
  draw->PopClipRect();
  draw->AddLine(ImVec2(min.x + half + 2.0f, min.y), ImVec2(min.x + half + 2.0f, min.y + size.y),
                IM_COL32(120, 120, 130, 255), 1.0f);
  const Component& component = source.object.components[part.component];
  std::vector<ImVec2> outline;
  for (const Vector2d& p : component.silhouette) outline.push_back(Screen(left, p));
  draw->AddPolyline(outline.data(), static_cast<int>(outline.size()), viz::ColorForName(part.type),
                    ImDrawFlags_Closed, 1.5f);
  viz::OverlayStyle style;
  style.line_thickness = 1.0f;
  viz::DrawProjectedCuboid(draw, left, source.calibration.camera, part.proxy,
                           IM_COL32(255, 255, 255, 160), style);
  const size_t n = std::min(part.reference_points_px.size(), part.target_points_px.size());
  for (size_t k = 0; k < n; k += 10) {
    draw->AddLine(Screen(left, part.reference_points_px[k]), Screen(right, part.target_points_px[k]),
                  IM_COL32(255, 255, 255, 60), 1.0f);
  }
  viz::OverlayStyle dots;
  dots.point_radius = 2.0f;
  viz::DrawPoints(draw, left, part.reference_points_px, IM_COL32(255, 220, 60, 255), dots);
  viz::DrawPoints(draw, right, part.target_points_px, IM_COL32(80, 220, 255, 255), dots);
  Caption(draw, ImVec2(min.x + 6, min.y + 4), IM_COL32(255, 220, 60, 255),
          "reference points a_ir, " + Stem(source.path));
  Caption(draw, ImVec2(right_min.x + 6, min.y + 4), IM_COL32(80, 220, 255, 255),
          "targets b_ir, base");
}

void ImageToolbar(AppState* state, const Composition* c) {
  ConjoinData& data = ConjoinState(state);
  ImGui::SetNextItemWidth(130.0f);
  if (ImGui::BeginCombo("##compose_view", ToString(data.view))) {
    for (ComposeView v : {ComposeView::kComposite, ComposeView::kBeforeColor, ComposeView::kWarp}) {
      if (ImGui::Selectable(ToString(v), v == data.view)) data.view = v;
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  if (data.view == ComposeView::kWarp && c != nullptr && !c->components.empty()) {
    ImGui::SetNextItemWidth(140.0f);
    const int k = std::clamp(data.warp_component, 0, static_cast<int>(c->components.size()) - 1);
    if (ImGui::BeginCombo("##warp_component", c->components[k].name.c_str())) {
      for (size_t i = 0; i < c->components.size(); ++i) {
        if (ImGui::Selectable(c->components[i].name.c_str(), static_cast<int>(i) == k)) {
          data.warp_component = static_cast<int>(i);
        }
      }
      ImGui::EndCombo();
    }
    return;
  }
  ImGui::Checkbox("targets", &data.show_targets);
  ImGui::SameLine();
  ImGui::Checkbox("slot points", &data.show_slot_points);
  ImGui::SameLine();
  ImGui::Checkbox("BFS", &data.show_bfs);
  if (c == nullptr) return;
  ImGui::SameLine();
  const int n = static_cast<int>(c->bfs.size());
  int steps = data.bfs_steps < 0 ? n : data.bfs_steps;
  ImGui::SetNextItemWidth(-1.0f);
  if (ImGui::SliderInt("##bfs_steps", &steps, 0, n, "BFS steps %d")) {
    data.bfs_steps = steps >= n ? -1 : steps;
  }
}

}  // namespace

void DrawConjoinImageView(AppState* state, GpuResources* gpu) {
  ConjoinData& data = ConjoinState(state);
  if (!data.tabs_offered) {
    // The stage's tabs are hidden until it is first active (View menu: conjoin, colour).
    state->set_shown("conjoin", true);
    state->set_shown("colour", true);
    data.tabs_offered = true;
  }
  const Composition* c = TheComposition(*state);
  ImageToolbar(state, c);
  if (NoComposition(*state)) return;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 min = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.x = std::max(size.x, 32.0f), size.y = std::max(size.y, 32.0f);
  ImGui::InvisibleButton("canvas", size);
  const bool hovered = ImGui::IsItemHovered();
  draw->PushClipRect(min, ImVec2(min.x + size.x, min.y + size.y), true);
  draw->AddRectFilled(min, ImVec2(min.x + size.x, min.y + size.y), IM_COL32(30, 30, 34, 255));
  if (data.view == ComposeView::kWarp && !c->components.empty()) {
    DrawWarp(state, gpu, *c, draw, min, size);
    draw->PopClipRect();
    return;
  }
  const ConjoinOutput& out = *DisplayedConjoin(*state);
  const bool before = data.view == ComposeView::kBeforeColor && !out.composite_before_color.empty();
  const Image& image = before ? out.composite_before_color : c->composite;
  viz::ImageTexture& texture =
      KeyedTexture(gpu, before ? "conjoin_before" : "conjoin_composite", data.output_version, image);
  const viz::ImageView view =
      DrawFitted(draw, texture, image.width, image.height, CompositePoints(*c), min, size);
  if (data.view == ComposeView::kComposite) DrawCompositeOverlays(data, *c, draw, view);
  if (data.view == ComposeView::kBeforeColor && out.composite_before_color.empty()) {
    Caption(draw, ImVec2(min.x + 6, min.y + 4), IM_COL32(230, 230, 230, 255),
            "colour is off: the composite as painted");
  }
  draw->PopClipRect();
  if (hovered) {
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const int k = ComponentAt(*c, view.ImageFromScreen(Vector2d(mouse.x, mouse.y)));
    if (k >= 0) {
      const ComposedComponent& part = c->components[k];
      ImGui::SetTooltip("%s from %s\nBFS order %d, moved (%.1f, %.1f) px", part.name.c_str(),
                        Stem(c->sources[part.source]->path).c_str(), part.bfs_order,
                        part.translation_px.x(), part.translation_px.y());
    }
  }
}

// ---- The 3D view.

void DrawConjoinSceneView(AppState* state, GpuResources* gpu) {
  if (ImGui::SmallButton("Fit view (F)")) state->fit_scene_view = true;
  ImGui::SameLine();
  ConjoinData& data = ConjoinState(state);
  ImGui::Checkbox("source proxies beside", &data.ghosts_beside);
  HelpMarker("The source proxies (before the 3D conjoin) are drawn ghosted, beside the "
             "conjoined ones or in place.");
  if (NoComposition(*state)) return;
  if (data.frame_next) state->fit_scene_view = true;  // a new base: frame its composition
  data.frame_next = false;
  const Composition& c = *TheComposition(*state);
  const StageSlot& slot = state->slot(kConjoinStage);
  std::vector<Vector3d> scales, translations;
  const std::vector<Cuboid> cuboids = ConjoinedAt(c, slot.trace, slot.iteration, &scales, &translations);
  Eigen::AlignedBox3d bounds;
  for (const Cuboid& cuboid : cuboids) {
    bounds.extend(cuboid.min_corner());
    bounds.extend(cuboid.max_corner());
  }
  const double extent = bounds.isEmpty() ? 1.0 : bounds.sizes().maxCoeff();
  const Vector3d beside = data.ghosts_beside ? Vector3d(1.3 * bounds.sizes().x() + 0.4 * extent, 0, 0)
                                             : Vector3d::Zero();
  const std::vector<int> highlighted = HighlightedComponents(*state);
  viz::Scene3d scene;
  const Vector3d slot_size = Vector3d::Constant(0.05 * extent);
  const auto transformed = [&](size_t i, const Vector3d& p) {
    const Cuboid& proxy = c.components[i].proxy;
    return Vector3d(scales[i].cwiseProduct(p - proxy.center) + proxy.center + translations[i]);
  };
  for (size_t i = 0; i < cuboids.size(); ++i) {
    const ComposedComponent& part = c.components[i];
    const bool lit = std::find(highlighted.begin(), highlighted.end(), static_cast<int>(i)) !=
                     highlighted.end();
    scene.cuboids.push_back({cuboids[i], lit ? IM_COL32(255, 255, 255, 255) : viz::ColorForName(part.type),
                             viz::CuboidStyle::kSolidWireframe});
    for (const Slot& s : part.slots) {
      const Vector3d at = transformed(i, s.contact_point);
      scene.slots.push_back({at, slot_size});
      scene.contacts.push_back(at);
      scene.slots.push_back({s.contact_point + beside, slot_size});  // on the ghost
    }
  }
  for (size_t i = 0; i < cuboids.size(); ++i) {
    Cuboid ghost = c.components[i].proxy;
    ghost.center += beside;
    scene.cuboids.push_back({ghost, viz::ColorForName(c.components[i].type), viz::CuboidStyle::kGhost});
  }
  for (const SlotPair& pair : c.pairs) {
    scene.links.push_back({transformed(pair.a, c.components[pair.a].slots[pair.slot_a].contact_point),
                           transformed(pair.b, c.components[pair.b].slots[pair.slot_b].contact_point),
                           viz::LinkKind::kOn});
  }
  const ImVec2 size = ImGui::GetContentRegionAvail();
  if (state->fit_scene_view && state->orbit.FitView(viz::SceneBounds(scene), size.x / std::max(1.0f, size.y))) {
    state->fit_scene_view = false;
  }
  const int hovered = viz::Scene3dWidget("conjoin_scene", &gpu->scene, scene, &state->orbit, ImVec2(-1, -1));
  if (hovered >= 0 && hovered < static_cast<int>(cuboids.size())) {
    ImGui::SetTooltip("%s: s (%.2f, %.2f, %.2f)", c.components[hovered].name.c_str(),
                      scales[hovered].x(), scales[hovered].y(), scales[hovered].z());
    state->hovered_component = FindComponentByName(*state, c.components[hovered].name);
  } else if (hovered >= static_cast<int>(cuboids.size())) {
    ImGui::SetTooltip("%s as fitted in %s", c.components[hovered - cuboids.size()].name.c_str(),
                      Stem(c.sources[c.components[hovered - cuboids.size()].source]->path).c_str());
  }
}

// ---- The conjoin tab.

namespace {

// The dataset's images per component type (their polygons' labels), read once per dataset.
void UpdateImagesWithType(AppState* state) {
  ConjoinData& data = ConjoinState(state);
  if (data.types_dataset == state->dataset_dir && !data.images_with_type.empty()) return;
  data.types_dataset = state->dataset_dir;
  data.images_with_type.clear();
  for (const DatasetEntry& entry : state->dataset) {
    if (!state->spec || entry.category != state->spec->name) continue;
    try {
      std::vector<std::string> seen;
      for (const LabelMeShape& shape : ReadLabelMe(entry.path).shapes) {
        if (shape.shape_type != "polygon" ||
            std::find(seen.begin(), seen.end(), shape.label) != seen.end()) {
          continue;
        }
        seen.push_back(shape.label);
        data.images_with_type[shape.label].push_back(entry.path);
      }
    } catch (const std::exception&) {
      // An unreadable annotation offers nothing to pick.
    }
  }
}

// The picked source of `type`, or "" for the base's own.
std::string PickedFrom(const ConjoinData& data, const std::string& type) {
  for (const ComposePart& part : data.parts) {
    if (part.component.substr(0, part.component.find('#')) == type) return part.from_path;
  }
  return "";
}

void PartPicker(AppState* state, GpuResources* gpu) {
  UpdateImagesWithType(state);
  ConjoinData& data = ConjoinState(state);
  ImGui::TextDisabled("base %s; parts (per type, the dataset's images that have it):",
                      Stem(state->annotation_path).c_str());
  for (const ComponentType& type : state->spec->types) {
    const std::string from = PickedFrom(data, type.name);
    const std::string shown = from.empty() ? "(base's own)" : Stem(from);
    ImGui::SetNextItemWidth(150.0f);
    if (!ImGui::BeginCombo(type.name.c_str(), shown.c_str())) continue;
    std::string chosen = "\x01";  // none
    if (ImGui::Selectable("(base's own)", from.empty())) chosen = "";
    for (const std::string& path : data.images_with_type[type.name]) {
      if (path == state->annotation_path) continue;
      if (ImGui::Selectable(Stem(path).c_str(), path == from)) chosen = path;
      const auto thumbnail = gpu->thumbnails.find(path);
      if (ImGui::IsItemHovered() && thumbnail != gpu->thumbnails.end()) {
        ImGui::BeginTooltip();
        const viz::ImageTexture& t = *thumbnail->second;
        ImGui::Image(t.imgui_id(), ImVec2(2.0f * t.width(), 2.0f * t.height()));
        ImGui::EndTooltip();
      }
    }
    ImGui::EndCombo();
    std::string why;
    if (chosen != "\x01" && !PickPart(state, type.name, chosen, &why)) ReportError(state, why);
  }
  if (ImGui::SmallButton("Compose")) RunStage(state, kConjoinStage);
}

void SlotPairBars(AppState* state, const Composition& c) {
  const StageSlot& slot = state->slot(kConjoinStage);
  const IterationRecord* record = CurrentRecord(slot);
  if (record == nullptr) {
    ImGui::TextDisabled("no conjoin iterations (direct mode, or not run)");
    return;
  }
  const std::vector<double> costs =
      SlotPairCosts(slot.trace, *record, static_cast<int>(c.pairs.size()));
  std::vector<viz::Bar> bars;
  for (size_t k = 0; k < c.pairs.size(); ++k) {
    const std::string& a = c.components[c.pairs[k].a].name;
    const std::string& b = c.components[c.pairs[k].b].name;
    bars.push_back({costs[k], "contact", a + "/" + b, {a, b}});
  }
  ImGui::Text("Ec per slot pair at iteration %d (contact point + both size terms)", slot.iteration);
  viz::BarChartOptions options;
  options.size = ImVec2(-1.0f, 130.0f);
  const int hovered = viz::BarChart("slot_pairs", bars, options);
  if (hovered >= 0) {
    state->hovered_component = FindComponentByName(*state, c.components[c.pairs[hovered].a].name);
  }
}

void ComponentTable(const AppState& state, const Composition& c) {
  const StageSlot& slot = state.slot(kConjoinStage);
  std::vector<Vector3d> scales, translations;
  ConjoinedAt(c, slot.trace, slot.iteration, &scales, &translations);
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_Borders |
                                ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_ScrollY;
  if (!ImGui::BeginTable("composed", 6, flags, ImVec2(0, std::max(80.0f, ImGui::GetContentRegionAvail().y)))) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  for (const char* h : {"component", "from", "s_i", "t_i", "BFS", "2D shift px"}) ImGui::TableSetupColumn(h);
  ImGui::TableHeadersRow();
  for (size_t i = 0; i < c.components.size(); ++i) {
    const ComposedComponent& part = c.components[i];
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::Text("%s%s", part.name.c_str(), part.mirrored ? " (mirror)" : "");
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(Stem(c.sources[part.source]->path).c_str());
    ImGui::TableNextColumn();
    ImGui::Text("%.3f %.3f %.3f", scales[i].x(), scales[i].y(), scales[i].z());
    ImGui::TableNextColumn();
    ImGui::Text("%.3f %.3f %.3f", translations[i].x(), translations[i].y(), translations[i].z());
    ImGui::TableNextColumn();
    ImGui::Text("%d", part.bfs_order);
    ImGui::TableNextColumn();
    ImGui::Text("%.1f %.1f", part.translation_px.x(), part.translation_px.y());
  }
  ImGui::EndTable();
}

}  // namespace

void DrawConjoinTab(AppState* state, GpuResources* gpu) {
  if (!state->spec || state->annotation_path.empty()) {
    ImGui::TextDisabled("Open an image of a dataset (the base) or a compose spec.");
    return;
  }
  PartPicker(state, gpu);
  const Composition* c = TheComposition(*state);
  if (c == nullptr) return;
  ImGui::Separator();
  ImGui::Text("E = %.4g (Ec %.3g  Es %.3g  Et %.3g) -> %.4g (Ec %.3g  Es %.3g  Et %.3g)",
              c->before.total(), c->before.contact, c->before.scale, c->before.translation,
              c->after.total(), c->after.contact, c->after.scale, c->after.translation);
  for (const std::string& warning : c->warnings) ImGui::TextDisabled("warning: %s", warning.c_str());
  SlotPairBars(state, *c);
  ComponentTable(*state, *c);
}

// ---- The colour tab.

namespace {

ImU32 Rgb(const Vector3d& lab) {
  const Vector3d rgb = Rgb255FromLab(lab);
  return IM_COL32(static_cast<int>(std::lround(rgb[0])), static_cast<int>(std::lround(rgb[1])),
                  static_cast<int>(std::lround(rgb[2])), 255);
}

// A row of swatches, `swatch` pixels wide each, wrapping at the panel's width; a hover names
// the colour.
void Swatches(const char* id, const std::vector<Vector3d>& lab, float swatch, int highlighted = -1) {
  ImGui::PushID(id);
  const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  for (size_t k = 0; k < lab.size(); ++k) {
    if (k > 0 && ImGui::GetItemRectMax().x + swatch + 2.0f < right) ImGui::SameLine(0.0f, 2.0f);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::PushID(static_cast<int>(k));
    ImGui::InvisibleButton("swatch", ImVec2(swatch, swatch));
    ImGui::PopID();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(at, ImVec2(at.x + swatch, at.y + swatch), Rgb(lab[k]));
    if (static_cast<int>(k) == highlighted) {
      draw->AddRect(at, ImVec2(at.x + swatch, at.y + swatch), IM_COL32(255, 255, 255, 255), 0, 0, 2.0f);
    }
    if (ImGui::IsItemHovered()) {
      const Vector3d rgb = Rgb255FromLab(lab[k]);
      ImGui::SetTooltip("#%zu  L*a*b* (%.1f, %.1f, %.1f)  rgb (%.0f, %.0f, %.0f)", k, lab[k].x(),
                        lab[k].y(), lab[k].z(), rgb.x(), rgb.y(), rgb.z());
    }
  }
  ImGui::PopID();
}

void BeforeAfter(AppState* state, GpuResources* gpu, const ConjoinOutput& out) {
  const ConjoinData& data = ConjoinState(*state);
  const Image& after = out.composition->composite;
  // The object's box (with a margin), as texture coordinates.
  const std::vector<Vector2d> points = CompositePoints(*out.composition);
  Vector2d lo(0, 0), hi(after.width, after.height);
  if (!points.empty()) {
    lo = hi = points.front();
    for (const Vector2d& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Vector2d margin = 0.1 * (hi - lo) + Vector2d::Constant(4.0);
    lo = (lo - margin).cwiseMax(Vector2d::Zero());
    hi = (hi + margin).cwiseMin(Vector2d(after.width, after.height));
  }
  const ImVec2 uv0(static_cast<float>(lo.x() / after.width), static_cast<float>(lo.y() / after.height));
  const ImVec2 uv1(static_cast<float>(hi.x() / after.width), static_cast<float>(hi.y() / after.height));
  const double aspect = (hi.x() - lo.x()) / std::max(1.0, hi.y() - lo.y());
  const float height = std::max(60.0f, ImGui::GetContentRegionAvail().y - 4.0f);
  const float width = std::min(static_cast<float>(height * aspect),
                               ImGui::GetContentRegionAvail().x / 2.0f - 8.0f);
  const ImVec2 size(width, static_cast<float>(width / aspect));
  ImGui::Image(KeyedTexture(gpu, "conjoin_before", data.output_version, out.composite_before_color).imgui_id(),
               size, uv0, uv1);
  ImGui::SameLine();
  ImGui::Image(KeyedTexture(gpu, "conjoin_composite", data.output_version, after).imgui_id(), size,
               uv0, uv1);
}

}  // namespace

void DrawColourTab(AppState* state, GpuResources* gpu) {
  const ConjoinOutput* out = DisplayedConjoin(*state);
  if (out == nullptr || !out->composition) {
    ImGui::TextDisabled("Not composed yet.");
    return;
  }
  const CompositionColor& color = out->composition->color;
  if (!color.applied) {
    ImGui::TextDisabled("Colour optimisation is off (the solver panel's \"colour\").");
    return;
  }
  ImGui::Text("%s: compatibility %.3f -> %.3f, objective %.3f, %d rounds; base hue %.0f deg",
              color.model.c_str(), color.compatibility_before, color.compatibility_after,
              color.objective, color.rounds, color.base_hue_deg);
  HelpMarker("Themes: 5 colours per image (k-means in CIE L*a*b*). Palette: 40 colours from all "
             "themes. Shifted: the palette's hues moved to the base component's hue with "
             "variation sigma. Chosen: per type, the shifted colour of highest compatibility.");
  const float swatch = 14.0f;
  if (ImGui::BeginTable("themes", 2, ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_ScrollY,
                        ImVec2(0, std::min(110.0f, 18.0f * color.dataset->themes.size() + 4.0f)))) {
    for (const ColorSet& theme : color.dataset->themes) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(Stem(theme.source).c_str());
      ImGui::TableNextColumn();
      Swatches(theme.source.c_str(), theme.lab, swatch);
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("palette (%zu)", color.dataset->palette.lab.size());
  Swatches("palette", color.dataset->palette.lab, swatch);
  ImGui::TextDisabled("shifted palette");
  Swatches("shifted", color.shifted.lab, swatch);
  if (ImGui::BeginTable("choices", 5, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) {
    for (const char* h : {"type", "own -> chosen", "palette #", "share", "gain"}) ImGui::TableSetupColumn(h);
    ImGui::TableHeadersRow();
    for (const ColorChoice& choice : color.choices) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(choice.type.c_str());
      ImGui::TableNextColumn();
      Swatches(choice.type.c_str(), {choice.own_lab, choice.chosen_lab}, swatch);
      ImGui::TableNextColumn();
      if (choice.palette_index < 0) {
        ImGui::TextDisabled("kept");
      } else {
        ImGui::Text("%d", choice.palette_index);
      }
      ImGui::TableNextColumn();
      ImGui::Text("%.2f", choice.weight);
      ImGui::TableNextColumn();
      ImGui::Text("%+.3f", choice.gain);
    }
    ImGui::EndTable();
  }
  ImGui::TextDisabled("before | after the colour transfer");
  BeforeAfter(state, gpu, *out);
}

}  // namespace viewaware::app
