// The BN stage's panels (stage_em.h): the EM curves of every candidate structure above J per
// candidate as bars (the image view), the posterior heat map with the hovered image (the 3D
// view), the gallery of synthesised objects and the CPTs (inspector tabs).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "app/gpu_resources.h"
#include "app/panels.h"
#include "app/session.h"
#include "app/stage_em.h"
#include "app/ui_util.h"
#include "viewaware/viz/plot.h"

namespace viewaware::app {
namespace fs = std::filesystem;
namespace {

constexpr ImU32 kChosen = IM_COL32(250, 200, 60, 255);
constexpr ImU32 kBar = IM_COL32(90, 150, 220, 255);
constexpr ImU32 kText = IM_COL32(220, 220, 225, 255);
constexpr ImU32 kDim = IM_COL32(140, 140, 150, 255);
const ImVec4 kWarning(1.0f, 0.65f, 0.25f, 1.0f);

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

// A candidate's colour: hues spread over the candidates.
ImU32 CandidateColor(int index, int count) {
  const float hue = static_cast<float>(index) / static_cast<float>(std::max(1, count));
  return ImColor::HSV(hue, 0.55f, 0.95f);
}

std::string Describe(const BnResult& result, int index) {
  const StructureCandidate& c = result.file.search.candidates[index];
  char text[160];
  std::snprintf(text, sizeof(text), "candidate %d (step %d): J = %.6g, ln P(O|theta) = %.6g, m = %d\n", index,
                c.step, c.bic, c.log_likelihood, c.parameters);
  return text + c.structure.ToString(result.file.data.types);
}

// Says why there is nothing to show; true when there is no network.
bool NoNetwork(const AppState& state) {
  if (EmState(state).result) return false;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const std::string& note = EmState(state).search_note;
  const char* text = state.slot(kEmStage).runner.running() ? "training: fitting the images and searching the structure..."
                     : !note.empty() ? note.c_str()
                                     : "No network: open a model file (workbench MODEL.json) or run em on an image's folder.";
  const ImVec2 size = ImGui::CalcTextSize(text);
  ImGui::SetCursorPos(ImVec2(ImGui::GetCursorPosX() + std::max(0.0f, (avail.x - size.x) / 2),
                             ImGui::GetCursorPosY() + std::max(0.0f, (avail.y - size.y) / 2)));
  ImGui::TextDisabled("%s", text);
  return true;
}

// ---- The EM curves, and the candidate list beside them.

// A structure by what the search grew: "R=2 seat=3 back=2" (the sizes above 1; "all 1").
std::string GrownSizes(const BnStructure& structure, const std::vector<std::string>& types) {
  std::string text = structure.r > 1 ? "R=" + std::to_string(structure.r) : "";
  for (size_t l = 0; l < structure.s.size() && l < types.size(); ++l) {
    if (structure.s[l] > 1) text += (text.empty() ? "" : " ") + types[l] + "=" + std::to_string(structure.s[l]);
  }
  return text.empty() ? "all 1" : text;
}

// Every candidate: its colour swatch, index (* the chosen one), J and structure; the hovered
// row lights its curve, a click selects it. Scrolls when the candidates outnumber the rows.
// `lit_curve`: the curve hovered in the plot or highlighted by a script.
void CandidateList(AppState* state, const BnResult& result, const ImVec2& size, int lit_curve) {
  EmData& data = EmState(state);
  const auto& candidates = result.file.search.candidates;
  const int n = static_cast<int>(result.traces.size());
  data.hovered_candidate = -1;
  if (!ImGui::BeginChild("bn_candidates", size, true)) {
    ImGui::EndChild();
    return;
  }
  ImGui::TextDisabled("      J       grown (else 1)");
  HelpMarker("Every candidate structure: its curve's colour, its index (* the chosen one), J and the "
             "domain sizes the search grew above 1. Hover a row to light its curve, click to select it.");
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float line = ImGui::GetTextLineHeight();
  char text[200];
  for (int i = 0; i < n && i < static_cast<int>(candidates.size()); ++i) {
    ImGui::PushID(i);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const bool chosen = i == result.file.search.chosen;
    std::snprintf(text, sizeof(text), "    %2d%s %-7.5g %s", i, chosen ? "*" : " ", candidates[i].bic,
                  GrownSizes(candidates[i].structure, result.file.data.types).c_str());
    if (ImGui::Selectable(text, i == data.candidate || i == lit_curve)) SelectCandidate(state, i);
    if (ImGui::IsItemHovered()) {
      data.hovered_candidate = i;
      ImGui::SetTooltip("%s%s", Describe(result, i).c_str(), chosen ? "\nthe chosen one" : "");
    }
    if (i == lit_curve) ImGui::SetScrollHereY(0.5f);  // a curve hovered in the plot: its row in view
    draw->AddRectFilled(ImVec2(at.x + 2, at.y + 2), ImVec2(at.x + 2 + line - 4, at.y + line - 2), CandidateColor(i, n));
    if (chosen) draw->AddRect(ImVec2(at.x + 1, at.y + 1), ImVec2(at.x + line - 1, at.y + line - 1), kChosen);
    ImGui::PopID();
  }
  data.drawn_list_rows = n;
  ImGui::EndChild();
}

void Curves(AppState* state, const BnResult& result, float height) {
  EmData& data = EmState(state);
  StageSlot& slot = state->slot(kEmStage);
  const int n = static_cast<int>(result.traces.size());
  std::vector<std::vector<double>> values(n);
  std::vector<viz::PlotSeries> series;
  for (int i = 0; i < n; ++i) {
    values[i] = MapObjective(result.traces[i]);
    series.push_back({"candidate " + std::to_string(i), nullptr, values[i].data(), static_cast<int>(values[i].size()),
                      CandidateColor(i, n), nullptr});
  }
  data.drawn_curves = n;
  if (n == 0) {
    ImGui::TextDisabled(slot.runner.running() ? "training..." : "No EM runs: press Run to re-train.");
    ImGui::Dummy(ImVec2(1, std::max(0.0f, height - ImGui::GetTextLineHeightWithSpacing())));
    return;
  }
  // The list beside the plot names every candidate (a legend row holds a handful).
  const float width = ImGui::GetContentRegionAvail().x;
  const float list_w = std::clamp(std::floor(width * 0.42f), 120.0f, 340.0f);
  viz::LinePlotOptions options;
  options.size = ImVec2(std::max(120.0f, width - list_w - ImGui::GetStyle().ItemSpacing.x), height);
  options.y_label = "ln P(O|theta) + ln P(theta)";
  options.markers = false;
  options.legend = false;
  options.highlighted = data.forced_candidate >= 0 ? data.forced_candidate : data.hovered_candidate;
  data.drawn_highlight = options.highlighted;
  int cursor = slot.iteration;
  const viz::LinePlotResult plot = viz::LinePlot("bn_curves", series, options, &data.curves_plot, &cursor);
  if (plot.cursor_changed) SetIteration(state, kEmStage, cursor);
  if (plot.hovered && plot.hovered_series >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    SelectCandidate(state, plot.hovered_series);
  }
  ImGui::SameLine();
  CandidateList(state, result, ImVec2(list_w, height), plot.hovered ? plot.hovered_series : data.forced_candidate);
}

// ---- J per candidate.

void Bars(AppState* state, const BnResult& result, const ImVec2& size) {
  EmData& data = EmState(state);
  const auto& candidates = result.file.search.candidates;
  const int n = static_cast<int>(candidates.size());
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("bn_bars", ImVec2(std::max(size.x, 32.0f), std::max(size.y, 32.0f)));
  const bool hovered = ImGui::IsItemHovered();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const StructureCandidate& c : candidates) {
    if (!std::isfinite(c.bic)) continue;
    lo = std::min(lo, c.bic);
    hi = std::max(hi, c.bic);
  }
  data.drawn_bars = n;
  data.drawn_chosen_bar = -1;
  if (n == 0 || !std::isfinite(lo)) return;
  const double span = std::max(hi - lo, 1e-9);
  const double floor = lo - 0.15 * span;  // the shortest bar keeps a visible height
  const float left = origin.x + 62.0f, right = origin.x + size.x - 10.0f;
  const float top = origin.y + 36.0f, bottom = origin.y + size.y - 20.0f;
  draw->AddRectFilled(ImVec2(left, top), ImVec2(right, bottom), IM_COL32(28, 28, 32, 255));
  char label[64];
  std::snprintf(label, sizeof(label), "%.5g", hi);
  draw->AddText(ImVec2(origin.x + 2, top - 6), kDim, label);
  std::snprintf(label, sizeof(label), "%.5g", floor);
  draw->AddText(ImVec2(origin.x + 2, bottom - 8), kDim, label);
  draw->AddText(ImVec2(left, origin.y + 2), kText, "J = ln P(O|G,theta) - m/2 ln K per candidate");
  const float slot_w = (right - left) / static_cast<float>(n);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  int under = -1;
  for (int i = 0; i < n; ++i) {
    const float x0 = left + i * slot_w + std::min(3.0f, slot_w * 0.15f), x1 = left + (i + 1) * slot_w - std::min(3.0f, slot_w * 0.15f);
    const bool chosen = i == result.file.search.chosen;
    if (hovered && mouse.x >= left + i * slot_w && mouse.x < left + (i + 1) * slot_w) under = i;
    if (std::isfinite(candidates[i].bic)) {
      const float y = bottom - static_cast<float>((candidates[i].bic - floor) / (hi - floor)) * (bottom - top);
      draw->AddRectFilled(ImVec2(x0, y), ImVec2(x1, bottom), chosen ? kChosen : kBar);
      if (i == data.candidate) draw->AddRect(ImVec2(x0 - 1, y - 1), ImVec2(x1 + 1, bottom + 1), IM_COL32_WHITE, 0, 0, 2.0f);
      if (chosen) {
        const char* mark = result.cancelled() ? "best so far" : "chosen";
        const float w = ImGui::CalcTextSize(mark).x;
        draw->AddText(ImVec2(std::clamp((x0 + x1 - w) / 2, left, right - w), y - 16), kChosen, mark);
        data.drawn_chosen_bar = i;
      }
    } else {
      draw->AddText(ImVec2((x0 + x1) / 2 - 3, bottom - 16), IM_COL32(230, 80, 80, 255), "x");
    }
    if (slot_w >= 14.0f || i % 2 == 0) {
      std::snprintf(label, sizeof(label), "%d", i);
      const float w = ImGui::CalcTextSize(label).x;
      draw->AddText(ImVec2((x0 + x1 - w) / 2, bottom + 3), i == data.candidate ? kText : kDim, label);
    }
  }
  if (under >= 0) {
    ImGui::SetTooltip("%s", Describe(result, under).c_str());
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) SelectCandidate(state, under);
  }
}

// ---- The posterior heat map.

ImU32 Heat(double p) {
  const float t = static_cast<float>(std::clamp(std::isfinite(p) ? p : 0.0, 0.0, 1.0));
  // dark blue -> teal -> yellow
  const float r = t < 0.5f ? 20 + 2 * t * 10 : 30 + (t - 0.5f) * 2 * 220;
  const float g = t < 0.5f ? 24 + 2 * t * 136 : 160 + (t - 0.5f) * 2 * 70;
  const float b = t < 0.5f ? 60 + 2 * t * 90 : 150 - (t - 0.5f) * 2 * 90;
  return IM_COL32(static_cast<int>(r), static_cast<int>(g), static_cast<int>(b), 255);
}

// One heat map column group: a variable and its states.
struct Group {
  std::string name;
  const Eigen::MatrixXd* p;  // K x states
  int first_state;           // the label of column 0 (R: 1; S_l: 0 = none)
};

void Preview(GpuResources* gpu, const BnResult& result, int k, const ImVec2& at, float width) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const Observation& o = result.file.data.observations[k];
  DatasetEntry entry;
  entry.path = o.source;
  entry.stem = Stem(o.source);
  float y = at.y;
  if (viz::ImageTexture* texture = ThumbnailFor(gpu, entry)) {
    const float h = width * texture->height() / std::max(1, texture->width());
    draw->AddImage(texture->imgui_id(), ImVec2(at.x, y), ImVec2(at.x + width, y + h));
    y += h + 4;
  }
  int r = 0;
  result.posterior.r.row(k).maxCoeff(&r);
  char text[96];
  std::snprintf(text, sizeof(text), "%s\nV = %d\nR = %d (%.2f)", entry.stem.c_str(), o.viewpoint, r + 1,
                result.posterior.r(k, r));
  draw->AddText(ImVec2(at.x, y), kText, text);
}

}  // namespace

void DrawBnCurvesView(AppState* state, GpuResources*) {
  PollGallery(state);
  if (NoNetwork(*state)) return;
  EmData& data = EmState(state);
  const std::shared_ptr<const BnResult> result = data.result;  // a click may replace it
  if (!data.tabs_offered) {
    for (const char* tab : {"gallery", "cpts"}) state->set_shown(tab, true);
    data.tabs_offered = true;
  }
  const StructureSearchSummary& search = result->file.search;
  if (!data.search_note.empty()) ImGui::TextColored(kWarning, "%s", data.search_note.c_str());
  if (search.chosen >= 0) {
    ImGui::Text("%zu candidates, %s %d: %s", search.candidates.size(), result->cancelled() ? "best so far" : "chosen",
                search.chosen, search.candidates[search.chosen].structure.ToString(result->file.data.types).c_str());
  } else {
    ImGui::TextDisabled("no structure search in the model file");
  }
  const float avail = ImGui::GetContentRegionAvail().y;
  Curves(state, *result, std::floor(avail * 0.58f));
  Bars(state, *result, ImVec2(ImGui::GetContentRegionAvail().x, ImGui::GetContentRegionAvail().y));
}

void DrawBnPosteriorView(AppState* state, GpuResources* gpu) {
  if (NoNetwork(*state)) return;
  EmData& data = EmState(state);
  const BnResult& result = *data.result;
  const TrainingSet& training = result.file.data;
  const int K = static_cast<int>(training.observations.size());
  std::vector<Group> groups = {{"R", &result.posterior.r, 1}};
  for (size_t l = 0; l < training.types.size() && l < result.posterior.s.size(); ++l) {
    if (result.file.model.structure.s[l] > 0) groups.push_back({training.types[l], &result.posterior.s[l], 0});
  }
  int columns = 0;
  for (const Group& g : groups) columns += static_cast<int>(g.p->cols());
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  ImGui::InvisibleButton("bn_heatmap", ImVec2(std::max(avail.x, 32.0f), std::max(avail.y, 32.0f)));
  const bool hovered = ImGui::IsItemHovered();
  const float preview_w = 128.0f, label_w = 70.0f, header_h = 34.0f;
  const float left = origin.x + label_w, top = origin.y + header_h;
  const float right = origin.x + avail.x - preview_w - 8.0f, bottom = origin.y + avail.y - 4.0f;
  data.drawn_rows = K;
  if (K == 0 || columns == 0 || right <= left || bottom <= top) return;
  const float cell_w = (right - left) / columns, cell_h = (bottom - top) / K;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  data.hovered_image = hovered && mouse.y >= top && mouse.y < bottom && mouse.x < right
                           ? std::clamp(static_cast<int>((mouse.y - top) / cell_h), 0, K - 1)
                           : -1;
  float x = left;
  for (const Group& g : groups) {
    const int states = static_cast<int>(g.p->cols());
    const float w = states * cell_w;
    std::string name = g.name;
    while (name.size() > 1 && ImGui::CalcTextSize(name.c_str()).x > w - 2) name.pop_back();
    draw->AddText(ImVec2(x + 2, origin.y + 2), kText, name.c_str());
    for (int s = 0; s < states; ++s) {
      const std::string label = (g.first_state == 0 && s == 0) ? "-" : std::to_string(s + g.first_state);
      if (cell_w >= ImGui::CalcTextSize(label.c_str()).x + 2) {
        draw->AddText(ImVec2(x + s * cell_w + 2, origin.y + 17), kDim, label.c_str());
      }
      for (int k = 0; k < K; ++k) {
        const ImVec2 a(x + s * cell_w, top + k * cell_h);
        draw->AddRectFilled(a, ImVec2(a.x + cell_w, a.y + cell_h), Heat((*g.p)(k, s)));
      }
    }
    draw->AddLine(ImVec2(x, origin.y + 2), ImVec2(x, bottom), IM_COL32(230, 230, 235, 255), 1.5f);
    x += w;
  }
  // Row labels where they fit: every n-th stem.
  const int every = std::max(1, static_cast<int>(std::ceil(ImGui::GetTextLineHeight() / std::max(cell_h, 1e-3f))));
  for (int k = 0; k < K; k += every) {
    draw->AddText(ImVec2(origin.x + 2, top + k * cell_h + (cell_h - ImGui::GetTextLineHeight()) / 2), kDim,
                  Stem(training.observations[k].source).c_str());
  }
  const int shown = data.hovered_image >= 0 ? data.hovered_image : data.forced_image;
  if (shown >= 0 && shown < K) {
    draw->AddRect(ImVec2(origin.x, top + shown * cell_h), ImVec2(right, top + (shown + 1) * cell_h),
                  IM_COL32_WHITE, 0, 0, 1.5f);
    Preview(gpu, result, shown, ImVec2(right + 8.0f, top), preview_w);
  } else {
    draw->AddText(ImVec2(right + 8.0f, top), kDim, "hover a row:\nits image");
  }
}

namespace {

// The texture of gallery item `index`, uploaded again for a new gallery.
viz::ImageTexture* GalleryTexture(GpuResources* gpu, const EmData& data, int index) {
  const Image& image = data.gallery[index].composite;
  if (image.empty()) return nullptr;
  auto& slot = gpu->stage_textures["bn_gallery:" + std::to_string(index)];
  if (!slot) slot = std::make_unique<GpuResources::KeyedTexture>();
  if (slot->version != data.gallery_version) {
    slot->texture.Upload(image);
    slot->version = data.gallery_version;
  }
  return &slot->texture;
}

void GalleryControls(AppState* state) {
  EmData& data = EmState(state);
  const int viewpoints = data.result ? data.result->file.data.viewpoints : 0;
  const std::string current = data.viewpoint < 0 ? "all (P(V))" : "V = " + std::to_string(data.viewpoint);
  ImGui::SetNextItemWidth(130.0f);
  bool changed = false;
  if (ImGui::BeginCombo("viewpoint", current.c_str())) {
    for (int v = -1; v < viewpoints; ++v) {
      const std::string name = v < 0 ? "all (P(V))" : "V = " + std::to_string(v);
      if (ImGui::Selectable(name.c_str(), v == data.viewpoint)) {
        data.viewpoint = v;
        changed = true;
      }
    }
    ImGui::EndCombo();
  }
  HelpMarker("The viewpoint cluster V: fixed (probabilities given V), or enumerated with P(V). "
             "A set is seen with the camera of the image supplying its base component.");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(90.0f);
  ImGui::SliderInt("objects", &data.gallery_count, 1, 32);
  changed |= ImGui::IsItemDeactivatedAfterEdit();
  if (changed) StartGallery(state);
  if (GalleryBusy(*state)) {
    const int total = std::max(1, data.job->total.load());
    const std::string overlay = std::to_string(data.job->done.load()) + " / " + std::to_string(total);
    ImGui::ProgressBar(static_cast<float>(data.job->done) / total, ImVec2(160, 0), overlay.c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) StopGallery(state);
  } else if (data.gallery_cancelled) {
    ImGui::TextColored(kWarning, "cancelled: %zu of %d composited", data.gallery.size(), data.gallery_requested);
  }
}

}  // namespace

void DrawBnGalleryTab(AppState* state, GpuResources* gpu) {
  PollGallery(state);
  if (NoNetwork(*state)) return;
  GalleryControls(state);
  EmData& data = EmState(state);
  if (data.gallery.empty()) {
    ImGui::TextDisabled("%s", GalleryBusy(*state)          ? "compositing..."
                              : data.gallery_cancelled     ? "Cancelled before the first composite."
                              : data.result->cancelled()   ? "The structure search was cancelled: Run finishes it (the "
                                                             "controls above composite the best so far)."
                                                           : "No component set above the threshold connects.");
    return;
  }
  const float cell = 128.0f;
  const int per_row = std::max(1, static_cast<int>(ImGui::GetContentRegionAvail().x / (cell + 8.0f)));
  for (int i = 0; i < static_cast<int>(data.gallery.size()); ++i) {
    const GalleryItem& item = data.gallery[i];
    if (i % per_row != 0) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::PushID(i);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const bool clicked = ImGui::InvisibleButton("object", ImVec2(cell, cell * 0.75f));
    const bool hovered = ImGui::IsItemHovered();
    state->item_rects["gallery_" + std::to_string(i)] = Rect{at.x, at.y, cell, cell * 0.75f};
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(at, ImVec2(at.x + cell, at.y + cell * 0.75f), IM_COL32(40, 40, 46, 255));
    if (viz::ImageTexture* texture = GalleryTexture(gpu, data, i)) {
      const float scale = std::min(cell / texture->width(), cell * 0.75f / texture->height());
      const float w = texture->width() * scale, h = texture->height() * scale;
      const ImVec2 a(at.x + (cell - w) / 2, at.y + (cell * 0.75f - h) / 2);
      draw->AddImage(texture->imgui_id(), a, ImVec2(a.x + w, a.y + h));
    } else {
      draw->AddText(ImVec2(at.x + 4, at.y + 4), IM_COL32(230, 80, 80, 255), "did not\ncompose");
    }
    if (hovered) draw->AddRect(at, ImVec2(at.x + cell, at.y + cell * 0.75f), kChosen, 0, 0, 2.0f);
    ImGui::Text("#%d p=%.2e", i + 1, item.set.probability);
    ImGui::TextDisabled("%d parts %d src%s", item.set.components(), item.set.source_images(),
                        item.set.is_new ? " new" : "");
    ImGui::PopID();
    ImGui::EndGroup();
    if (hovered) {
      std::string parts;
      const TrainingSet& training = data.result->file.data;
      for (size_t l = 0; l < item.set.sources.size(); ++l) {
        if (item.set.sources[l] < 0) continue;
        parts += training.types[l] + " from " + Stem(training.observations[item.set.sources[l]].source) + "\n";
      }
      ImGui::SetTooltip("V = %d, P = %.3g\n%s%s\nclick: open it in the compose stage", item.set.viewpoint,
                        item.set.probability, parts.c_str(), item.error.c_str());
    }
    if (clicked) {
      std::string why;
      if (!OpenGalleryItem(state, i, &why)) ReportError(state, "gallery: " + why);
      return;  // the stages were reset: the gallery is drawn again next frame
    }
  }
}

namespace {

// A CPT: rows (row_label i), columns (column labels), values.
void CptTable(AppState* state, const char* id, const Eigen::MatrixXd& p, const std::string& row_name,
              int row_base, const std::vector<std::string>& columns) {
  if (p.size() == 0) return;
  const int cols = static_cast<int>(p.cols());
  if (!ImGui::BeginTable(id, cols + 1, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingFixedFit)) return;
  ImGui::TableNextRow();
  ImGui::TableNextColumn();
  TableCellText(state, row_name.c_str(), ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  for (int c = 0; c < cols; ++c) {
    ImGui::TableNextColumn();
    TableCellText(state, columns[c].c_str(), ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  }
  char text[32];
  for (int r = 0; r < p.rows(); ++r) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    const std::string name = p.rows() == 1 ? "" : row_name + "=" + std::to_string(r + row_base);
    TableCellText(state, name.c_str());
    for (int c = 0; c < cols; ++c) {
      ImGui::TableNextColumn();
      std::snprintf(text, sizeof(text), "%.3f", p(r, c));
      TableCellText(state, text);
    }
  }
  ImGui::EndTable();
}

std::vector<std::string> Labels(int count, int base, const std::string& prefix = "") {
  std::vector<std::string> labels;
  for (int i = 0; i < count; ++i) labels.push_back(prefix + std::to_string(i + base));
  return labels;
}

}  // namespace

void DrawBnCptTab(AppState* state, GpuResources*) {
  if (NoNetwork(*state)) return;
  EmData& data = EmState(state);
  const BnModel& model = data.result->file.model;
  const int R = model.structure.r;
  ImGui::TextUnformatted("P(R)");
  CptTable(state, "p_r", model.p_r.transpose(), "R", 1, Labels(R, 1, "R="));
  ImGui::TextUnformatted("P(V)");
  CptTable(state, "p_v", model.p_v.transpose(), "V", 0, Labels(model.viewpoints, 0, "V="));
  const int v = std::clamp(data.viewpoint, 0, std::max(0, model.viewpoints - 1));
  for (size_t l = 0; l < model.types.size() && l < model.type_models.size(); ++l) {
    const TypeModel& t = model.type_models[l];
    if (!ImGui::CollapsingHeader(model.types[l].c_str(), l == 0 ? ImGuiTreeNodeFlags_DefaultOpen : 0)) continue;
    ImGui::PushID(static_cast<int>(l));
    std::vector<std::string> counts;
    for (int c : t.count_values) counts.push_back("N=" + std::to_string(c));
    ImGui::TextDisabled("P(N | R)");
    CptTable(state, "p_n", t.p_count, "R", 1, counts);
    if (v < static_cast<int>(t.p_style.size()) && t.p_style[v].cols() > 0) {
      ImGui::TextDisabled("P(S | R, V = %d, N > 0)  (the gallery's viewpoint)", v);
      CptTable(state, "p_s", t.p_style[v], "R", 1, Labels(static_cast<int>(t.p_style[v].cols()), 1, "S="));
    }
    ImGui::PopID();
  }
}

}  // namespace viewaware::app
