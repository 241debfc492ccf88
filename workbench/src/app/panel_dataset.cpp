// The dataset browser: one row per annotation with its thumbnail, stem and category.
#include <imgui.h>

#include <algorithm>

#include "app/panels.h"
#include "app/session.h"
#include "viewaware/errors.h"
#include "viewaware/labelme.h"

namespace viewaware::app {
namespace {

constexpr int kThumbWidth = 64;

// Box-filtered thumbnail of the annotation's image.
Image Thumbnail(const Image& image) {
  const int w = kThumbWidth;
  const int h = std::max(1, image.height * w / std::max(1, image.width));
  Image out(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int x0 = x * image.width / w, x1 = std::max(x0 + 1, (x + 1) * image.width / w);
      const int y0 = y * image.height / h, y1 = std::max(y0 + 1, (y + 1) * image.height / h);
      int sum[3] = {0, 0, 0}, n = 0;
      for (int yy = y0; yy < y1; ++yy) {
        for (int xx = x0; xx < x1; ++xx) {
          const std::uint8_t* p = image.at(xx, yy);
          for (int c = 0; c < 3; ++c) sum[c] += p[std::min(c, image.channels - 1)];
          ++n;
        }
      }
      for (int c = 0; c < 3; ++c) out.at(x, y)[c] = static_cast<std::uint8_t>(sum[c] / n);
    }
  }
  return out;
}

viz::ImageTexture* ThumbnailFor(GpuResources* gpu, const DatasetEntry& entry) {
  auto it = gpu->thumbnails.find(entry.path);
  if (it != gpu->thumbnails.end()) return it->second.get();
  if (gpu->thumbnail_errors.count(entry.path)) return nullptr;
  try {
    const Image image = LoadLabelMeImage(ReadLabelMe(entry.path));
    auto texture = std::make_unique<viz::ImageTexture>();
    texture->Upload(Thumbnail(image));
    return (gpu->thumbnails[entry.path] = std::move(texture)).get();
  } catch (const InputError& e) {
    gpu->thumbnail_errors[entry.path] = e.what();
    return nullptr;
  }
}

}  // namespace

void DrawDatasetPanel(AppState* state, GpuResources* gpu) {
  if (state->dataset.empty()) {
    ImGui::TextWrapped("No dataset open. File > Open dataset folder, or the built-in demo.");
    if (ImGui::Button("Open the built-in demo")) EnsureDemoDataset(state);
    return;
  }
  ImGui::TextDisabled("%d annotations", static_cast<int>(state->dataset.size()));
  ImGui::BeginChild("entries");
  // Thumbnails upload lazily, a few per frame, so opening a big folder stays responsive.
  int uploads = 0;
  for (size_t i = 0; i < state->dataset.size(); ++i) {
    const DatasetEntry& entry = state->dataset[i];
    ImGui::PushID(static_cast<int>(i));
    const bool selected = static_cast<int>(i) == state->selected_entry;
    const ImVec2 row = ImGui::GetCursorScreenPos();
    const float row_h = 50.0f;
    if (ImGui::Selectable("##row", selected, 0, ImVec2(0, row_h))) {
      SelectEntry(state, static_cast<int>(i));
    }
    const bool visible = ImGui::IsItemVisible();
    viz::ImageTexture* thumb = nullptr;
    if (visible && (gpu->thumbnails.count(entry.path) || uploads < 4)) {
      if (!gpu->thumbnails.count(entry.path)) ++uploads;
      thumb = ThumbnailFor(gpu, entry);
    }
    ImDrawList* draw = ImGui::GetWindowDrawList();
    if (thumb != nullptr) {
      const float th = std::min(row_h - 2.0f, static_cast<float>(thumb->height()));
      const float tw = th * thumb->width() / std::max(1, thumb->height());
      draw->AddImage(thumb->imgui_id(), ImVec2(row.x + 2, row.y + 1),
                     ImVec2(row.x + 2 + tw, row.y + 1 + th));
    }
    draw->AddText(ImVec2(row.x + kThumbWidth + 10, row.y + 8), ImGui::GetColorU32(ImGuiCol_Text),
                  entry.stem.c_str());
    const std::string category = entry.category.empty() ? "(no category)" : entry.category;
    draw->AddText(ImVec2(row.x + kThumbWidth + 10, row.y + 26),
                  ImGui::GetColorU32(ImGuiCol_TextDisabled), category.c_str());
    ImGui::PopID();
  }
  ImGui::EndChild();
}

}  // namespace viewaware::app
