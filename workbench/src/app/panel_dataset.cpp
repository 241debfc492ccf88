// The dataset browser: one row per annotation with its thumbnail, stem and category.
#include <imgui.h>

#include <algorithm>
#include <cctype>

#include "app/panels.h"
#include "app/session.h"
#include "viewaware/category.h"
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

}  // namespace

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

namespace {

// The category picker: the spec beside each file, or one built-in category for all of them
// (as --category). Changing it re-reads the folder and re-opens the selected image.
void CategoryPicker(AppState* state) {
  const std::string current = state->category.empty() ? "category.json" : state->category;
  ImGui::SetNextItemWidth(-1.0f);
  if (!ImGui::BeginCombo("##category", ("category: " + current).c_str())) return;
  std::vector<std::string> choices = {""};
  for (const std::string& name : BuiltinCategoryNames()) choices.push_back(name);
  std::string chosen = state->category;
  bool changed = false;
  for (const std::string& name : choices) {
    if (ImGui::Selectable(name.empty() ? "category.json beside each file" : name.c_str(),
                          name == state->category)) {
      chosen = name;
      changed = chosen != state->category;
    }
  }
  ImGui::EndCombo();
  if (!changed) return;
  // Re-reading the folder re-opens the annotation from its file: asked first.
  UnlessUnsaved(state, "change the category", [chosen](AppState* s) {
    s->category = chosen;
    const std::string open = s->annotation_path;
    const int selected = s->selected_entry;
    if (!s->dataset_dir.empty()) OpenDataset(s, s->dataset_dir);
    if (open.empty()) return;
    const int index = FindEntry(*s, open);
    if (index >= 0) {
      SelectEntry(s, index);
    } else {
      OpenAnnotation(s, open);
      s->selected_entry = selected;
    }
  });
}

}  // namespace

void DrawDatasetPanel(AppState* state, GpuResources* gpu) {
  CategoryPicker(state);
  if (state->dataset.empty()) {
    ImGui::TextWrapped("No dataset open. File > Open dataset folder, or the built-in demo.");
    if (ImGui::Button("Open the built-in demo")) {
      UnlessUnsaved(state, "open the demo", [](AppState* s) { EnsureDemoDataset(s); });
    }
    return;
  }
  ImGui::SetNextItemWidth(-1.0f);
  ImGui::InputTextWithHint("##filter", "filter (name or category)", state->dataset_filter,
                           sizeof(state->dataset_filter));
  const std::vector<int> rows = FilteredEntries(*state);
  ImGui::TextDisabled("%d of %d annotations", static_cast<int>(rows.size()),
                      static_cast<int>(state->dataset.size()));
  ImGui::BeginChild("entries");
  // The list's and its visible rows' rectangles go to state->item_rects (for tests).
  const ImVec2 list_min = ImGui::GetWindowPos(), list_size = ImGui::GetWindowSize();
  state->item_rects["dataset_list"] = Rect{list_min.x, list_min.y, list_size.x, list_size.y};
  // Thumbnails upload lazily, a few per frame, so opening a big folder stays responsive.
  int uploads = 0;
  const float row_h = 2.0f * ImGui::GetTextLineHeight() + 6.0f;
  for (const int i : rows) {
    const DatasetEntry& entry = state->dataset[i];
    ImGui::PushID(i);
    const bool selected = i == state->selected_entry;
    const ImVec2 row = ImGui::GetCursorScreenPos();
    if (ImGui::Selectable("##row", selected, 0, ImVec2(0, row_h)) && !selected) {
      UnlessUnsaved(state, "open " + entry.stem, [i](AppState* s) { SelectEntry(s, i); });
    }
    if (selected && state->scroll_to_selected) {
      ImGui::SetScrollHereY();
      state->scroll_to_selected = false;
    }
    const bool visible = ImGui::IsItemVisible();
    if (visible) {
      const ImVec2 size = ImGui::GetItemRectSize();
      state->item_rects["dataset_row_" + std::to_string(i)] = Rect{row.x, row.y, size.x, size.y};
    }
    viz::ImageTexture* thumb = nullptr;
    if (visible && (gpu->thumbnails.count(entry.path) || uploads < 4)) {
      if (!gpu->thumbnails.count(entry.path)) ++uploads;
      thumb = ThumbnailFor(gpu, entry);
    }
    ImDrawList* draw = ImGui::GetWindowDrawList();
    float text_x = row.x + 4;
    if (thumb != nullptr) {
      const float th = row_h - 2.0f;
      const float tw = th * thumb->width() / std::max(1, thumb->height());
      draw->AddImage(thumb->imgui_id(), ImVec2(row.x + 2, row.y + 1),
                     ImVec2(row.x + 2 + tw, row.y + 1 + th));
      text_x = row.x + tw + 8;
    } else {
      text_x = row.x + row_h * 4.0f / 3.0f + 8;
    }
    draw->AddText(ImVec2(text_x, row.y + 2), ImGui::GetColorU32(ImGuiCol_Text), entry.stem.c_str());
    if (selected && visible) {
      const float right = row.x + ImGui::GetItemRectSize().x;
      state->item_rects["dataset_selected_text"] = Rect{text_x, row.y, right - text_x, row_h};
    }
    const std::string category = entry.category.empty() ? "(no category)" : entry.category;
    // On the selected row's blue the disabled grey is unreadable: the text colour, dimmed.
    const ImU32 second = selected ? IM_COL32(225, 230, 240, 255)
                                  : ImGui::GetColorU32(ImGuiCol_TextDisabled);
    draw->AddText(ImVec2(text_x, row.y + 4 + ImGui::GetTextLineHeight()), second,
                  category.c_str());
    ImGui::PopID();
  }
  ImGui::EndChild();
}

}  // namespace viewaware::app
