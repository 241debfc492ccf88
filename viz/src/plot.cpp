#include "viewaware/viz/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <utility>

#include "viewaware/viz/overlay.h"

namespace viewaware::viz {

namespace {

constexpr float kLeftMargin = 62.0f;    // y tick labels
constexpr float kBottomMargin = 34.0f;  // x tick labels and the x label
constexpr float kTopMargin = 20.0f;     // legend row
constexpr float kRightMargin = 10.0f;

struct Rect {
  ImVec2 min, max;
  float width() const { return max.x - min.x; }
  float height() const { return max.y - min.y; }
  bool Contains(const ImVec2& p) const {
    return p.x >= min.x && p.x < max.x && p.y >= min.y && p.y < max.y;
  }
};

ImVec2 ResolveSize(const ImVec2& size) {
  const ImVec2 available = ImGui::GetContentRegionAvail();
  return ImVec2(size.x > 0.0f ? size.x : std::max(120.0f, available.x),
                size.y > 0.0f ? size.y : std::max(80.0f, available.y));
}

// A widget's rectangle at the cursor (size resolved against the space available) and the
// plotting area inside its margins.
struct WidgetLayout {
  ImVec2 size;
  Rect frame, area;
};

WidgetLayout LayoutAtCursor(const ImVec2& requested_size, float top_margin) {
  WidgetLayout layout;
  layout.size = ResolveSize(requested_size);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  layout.frame = {origin, ImVec2(origin.x + layout.size.x, origin.y + layout.size.y)};
  layout.area = {ImVec2(layout.frame.min.x + kLeftMargin, layout.frame.min.y + top_margin),
                 ImVec2(layout.frame.max.x - kRightMargin, layout.frame.max.y - kBottomMargin)};
  return layout;
}

double NiceStep(double span, int target_ticks) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / std::max(1, target_ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / magnitude;
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.0 ? 2.0 : fraction < 7.0 ? 5.0 : 10.0;
  return nice * magnitude;
}

std::string FormatValue(double value) {
  char buffer[32];
  if (std::abs(value) < 1e-12) value = 0.0;
  std::snprintf(buffer, sizeof(buffer), "%.4g", value);
  return buffer;
}

// Tick positions (axis units) and labels of a y axis whose coordinates span [lo, hi].
std::vector<std::pair<double, std::string>> YTicks(const Rect& area, double lo, double hi, AxisScale scale,
                                                   double threshold) {
  const int target = std::max(2, static_cast<int>(area.height() / 40.0f));
  std::vector<std::pair<double, std::string>> ticks;
  if (scale == AxisScale::kSymlog) {
    for (double v : SymlogTicks(lo, hi, threshold, target)) {
      ticks.push_back({ScaleForward(scale, v, threshold), FormatValue(v)});
    }
    return ticks;
  }
  double step = NiceStep(hi - lo, target);
  if (scale == AxisScale::kLog10) step = std::max(1.0, std::round(step));  // whole decades
  const double first = std::ceil(lo / step) * step;
  for (double c = first; c <= hi + 1e-9 * step; c += step) {
    if (scale == AxisScale::kLog10) {
      char buffer[32];
      std::snprintf(buffer, sizeof(buffer), "1e%d", static_cast<int>(std::lround(c)));
      ticks.push_back({c, buffer});
    } else {
      ticks.push_back({c, FormatValue(c)});
    }
  }
  // A log axis over less than a decade or two would show one label or none: the ends too.
  if (scale == AxisScale::kLog10 && ticks.size() < 2) {
    const float min_gap = 1.2f * ImGui::GetTextLineHeight();
    for (double c : {lo, hi}) {
      bool clear = true;
      for (const auto& tick : ticks) {
        clear = clear && std::abs(tick.first - c) / (hi - lo) * area.height() > min_gap;
      }
      if (clear) ticks.push_back({c, FormatValue(std::pow(10.0, c))});
    }
  }
  return ticks;
}

// Grid lines and labels of a y axis whose coordinates (after scaling) span [lo, hi]; a label
// closer than a text line to the last one drawn is left out (symlog ticks are uneven).
// Returns the labels drawn.
std::vector<std::string> DrawYAxis(ImDrawList* draw_list, const Rect& area, double lo, double hi, AxisScale scale,
               double threshold) {
  const ImU32 grid = ImGui::GetColorU32(ImGuiCol_Border, 0.6f);
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  std::vector<std::string> labels;
  float last_y = std::numeric_limits<float>::infinity();
  for (const auto& [c, label] : YTicks(area, lo, hi, scale, threshold)) {
    const float y = static_cast<float>(area.max.y - (c - lo) / (hi - lo) * area.height());
    if (std::abs(last_y - y) < ImGui::GetTextLineHeight()) continue;
    last_y = y;
    labels.push_back(label);
    draw_list->AddLine(ImVec2(area.min.x, y), ImVec2(area.max.x, y), grid, 1.0f);
    const ImVec2 size = ImGui::CalcTextSize(label.c_str());
    const float label_y = std::clamp(std::floor(y - 0.5f * size.y), area.min.y - 0.5f * size.y,
                                     area.max.y - 0.5f * size.y);
    draw_list->AddText(ImVec2(area.min.x - size.x - 6.0f, label_y), text, label.c_str());
  }
  return labels;
}

// An x axis' label, centred below its tick labels.
void DrawAxisLabelBelow(ImDrawList* draw_list, const Rect& area, const char* label) {
  const ImVec2 size = ImGui::CalcTextSize(label);
  draw_list->AddText(
      ImVec2(std::floor(area.min.x + 0.5f * (area.width() - size.x)), area.max.y + 17.0f),
      ImGui::GetColorU32(ImGuiCol_Text), label);
}

// Returns the tick labels drawn.
std::vector<std::string> DrawXAxis(ImDrawList* draw_list, const Rect& area, double lo, double hi,
                                   bool integers, const char* label) {
  const ImU32 grid = ImGui::GetColorU32(ImGuiCol_Border, 0.6f);
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  const int target = std::max(2, static_cast<int>(area.width() / 90.0f));
  double step = NiceStep(hi - lo, target);
  if (integers) step = std::max(1.0, std::round(step));
  const double first = std::ceil(lo / step) * step;
  std::vector<std::string> labels;
  for (double c = first; c <= hi + 1e-9 * step; c += step) {
    const float x = static_cast<float>(area.min.x + (c - lo) / (hi - lo) * area.width());
    draw_list->AddLine(ImVec2(x, area.min.y), ImVec2(x, area.max.y), grid, 1.0f);
    const std::string tick = FormatValue(c);
    const ImVec2 size = ImGui::CalcTextSize(tick.c_str());
    draw_list->AddText(ImVec2(std::floor(x - 0.5f * size.x), area.max.y + 3.0f), text,
                       tick.c_str());
    labels.push_back(tick);
  }
  if (label != nullptr && label[0] != '\0') DrawAxisLabelBelow(draw_list, area, label);
  return labels;
}

double SeriesX(const PlotSeries& s, int i) { return s.xs ? s.xs[i] : static_cast<double>(i); }

// First index with x >= value (xs sorted).
int LowerBound(const PlotSeries& s, double value) {
  if (s.xs == nullptr) {
    return std::clamp(static_cast<int>(std::ceil(value)), 0, s.count);
  }
  return static_cast<int>(std::lower_bound(s.xs, s.xs + s.count, value) - s.xs);
}

bool Plottable(AxisScale scale, double y) {
  return std::isfinite(y) && (scale != AxisScale::kLog10 || y > 0.0);
}

struct LegendItem {
  Rect rect;
  int series;
};

std::vector<LegendItem> LayoutLegend(const ImVec2& origin, float max_x,
                                     const std::vector<std::string>& names) {
  std::vector<LegendItem> items;
  float x = origin.x;
  for (size_t i = 0; i < names.size(); ++i) {
    const float width = 16.0f + ImGui::CalcTextSize(names[i].c_str()).x + 12.0f;
    if (x + width > max_x && x > origin.x) break;
    items.push_back({{ImVec2(x, origin.y), ImVec2(x + width, origin.y + 16.0f)},
                     static_cast<int>(i)});
    x += width;
  }
  return items;
}

void DrawLegend(ImDrawList* draw_list, const std::vector<LegendItem>& items,
                const std::vector<std::string>& names, const std::vector<ImU32>& colors,
                const std::vector<bool>& hidden) {
  const ImU32 text = ImGui::GetColorU32(ImGuiCol_Text);
  const ImU32 dim = ImGui::GetColorU32(ImGuiCol_TextDisabled);
  for (const LegendItem& item : items) {
    const bool off = item.series < static_cast<int>(hidden.size()) && hidden[item.series];
    const ImVec2 box_min(item.rect.min.x, item.rect.min.y + 3.0f);
    const ImVec2 box_max(box_min.x + 10.0f, box_min.y + 10.0f);
    if (off) {
      draw_list->AddRect(box_min, box_max, colors[item.series]);
    } else {
      draw_list->AddRectFilled(box_min, box_max, colors[item.series]);
    }
    draw_list->AddText(ImVec2(item.rect.min.x + 14.0f, item.rect.min.y + 1.0f), off ? dim : text,
                       names[item.series].c_str());
  }
}

void DrawRejectedMarker(ImDrawList* draw_list, const ImVec2& p, float r) {
  const ImU32 red = IM_COL32(235, 50, 50, 255);
  draw_list->AddLine(ImVec2(p.x - r, p.y - r), ImVec2(p.x + r, p.y + r), red, 1.5f);
  draw_list->AddLine(ImVec2(p.x - r, p.y + r), ImVec2(p.x + r, p.y - r), red, 1.5f);
}

}  // namespace

const char* ToString(AxisScale scale) {
  switch (scale) {
    case AxisScale::kLinear: return "linear";
    case AxisScale::kLog10: return "log10";
    case AxisScale::kSymlog: return "symlog";
  }
  return "?";
}

bool AxisScaleFromString(const std::string& name, AxisScale* scale) {
  for (AxisScale s : {AxisScale::kLinear, AxisScale::kLog10, AxisScale::kSymlog}) {
    if (name == ToString(s)) {
      *scale = s;
      return true;
    }
  }
  return false;
}

double ScaleForward(AxisScale scale, double value, double linear_threshold) {
  switch (scale) {
    case AxisScale::kLinear: return value;
    case AxisScale::kLog10: return std::log10(std::max(value, 1e-300));
    case AxisScale::kSymlog:
      return std::copysign(std::log10(1.0 + std::abs(value) / linear_threshold), value);
  }
  return value;
}

double ScaleInverse(AxisScale scale, double coordinate, double linear_threshold) {
  switch (scale) {
    case AxisScale::kLinear: return coordinate;
    case AxisScale::kLog10: return std::pow(10.0, coordinate);
    case AxisScale::kSymlog:
      return std::copysign(linear_threshold * (std::pow(10.0, std::abs(coordinate)) - 1.0),
                           coordinate);
  }
  return coordinate;
}

std::vector<double> SymlogTicks(double lo, double hi, double linear_threshold, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || !(linear_threshold > 0.0)) return ticks;
  // The ends in data units, widened by the round trip's rounding (the ends of [-1500, -960]
  // come back as -1499.9999999 and -960.0000001).
  const double v_lo = ScaleInverse(AxisScale::kSymlog, lo, linear_threshold) * (lo < 0 ? 1 + 1e-12 : 1 - 1e-12);
  const double v_hi = ScaleInverse(AxisScale::kSymlog, hi, linear_threshold) * (hi > 0 ? 1 + 1e-12 : 1 - 1e-12);
  const double largest = std::max(std::abs(v_lo), std::abs(v_hi));
  const int decades = std::max(0, static_cast<int>(std::floor(std::log10(largest / linear_threshold))) + 1);
  const auto inside = [&](double v) { return v >= v_lo && v <= v_hi; };
  // 0 and ±m·c·10^k for the multipliers given, every `every`-th decade.
  const auto collect = [&](std::initializer_list<double> multipliers, int every) {
    std::vector<double> values;
    if (inside(0.0)) values.push_back(0.0);
    for (int k = 0; k < decades; k += every) {
      for (double m : multipliers) {
        const double v = m * linear_threshold * std::pow(10.0, k);
        for (double signed_v : {v, -v}) {
          if (inside(signed_v)) values.push_back(signed_v);
        }
      }
    }
    std::sort(values.begin(), values.end());
    return values;
  };
  ticks = collect({1.0}, 1);
  for (int every = 2; static_cast<int>(ticks.size()) > std::max(2, target); ++every) ticks = collect({1.0}, every);
  if (ticks.size() >= 2) return ticks;
  ticks = collect({1.0, 2.0, 5.0}, 1);
  if (ticks.size() >= 2) return ticks;
  // Within a decade: round values, evenly spaced in data units.
  ticks.clear();
  const double step = NiceStep(v_hi - v_lo, std::max(2, target));
  for (double v = std::ceil(v_lo / step) * step; v <= v_hi + 1e-9 * step; v += step) {
    ticks.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return ticks;
}

std::vector<int> DecimateMinMax(const double* xs, const double* ys, int count, double x_min,
                                double x_max, int columns) {
  std::vector<int> kept;
  if (count <= 0 || columns <= 0) return kept;
  kept.reserve(std::min<size_t>(count, static_cast<size_t>(columns) * 4));
  const double span = x_max - x_min;
  const auto column_of = [&](int i) {
    const double x = xs ? xs[i] : static_cast<double>(i);
    if (!(span > 0.0)) return 0;
    return std::clamp(static_cast<int>(std::floor((x - x_min) / span * columns)), 0,
                      columns - 1);
  };
  int i = 0;
  while (i < count) {
    const int column = column_of(i);
    const int first = i;
    int lowest = -1, highest = -1;
    int last = i;
    for (; i < count && column_of(i) == column; ++i) {
      last = i;
      if (!std::isfinite(ys[i])) continue;
      if (lowest < 0 || ys[i] < ys[lowest]) lowest = i;
      if (highest < 0 || ys[i] > ys[highest]) highest = i;
    }
    int picks[4] = {first, lowest, highest, last};
    std::sort(picks, picks + 4);
    for (int p : picks) {
      if (p >= 0 && (kept.empty() || kept.back() != p)) kept.push_back(p);
    }
  }
  return kept;
}

namespace {

// The plot area's mapping between data (x, and y as an axis coordinate after scaling) and
// screen pixels, for the visible range of a LinePlotState.
struct PlotMapping {
  Rect area;
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  double x_span = 1.0, y_span = 1.0;  // max - min

  float ScreenX(double x) const {
    return static_cast<float>(area.min.x + (x - x_min) / x_span * area.width());
  }
  float ScreenY(double c) const {
    return static_cast<float>(area.max.y - (c - y_min) / y_span * area.height());
  }
  double DataX(float sx) const { return x_min + (sx - area.min.x) / area.width() * x_span; }
  double DataY(float sy) const { return y_min + (area.max.y - sy) / area.height() * y_span; }
};

PlotMapping MapVisibleRange(const Rect& area, const LinePlotState& state) {
  PlotMapping map;
  map.area = area;
  map.x_min = state.x_min, map.x_max = state.x_max;
  map.y_min = state.y_min, map.y_max = state.y_max;
  map.x_span = state.x_max - state.x_min;
  map.y_span = state.y_max - state.y_min;
  return map;
}

// Point i of a series on the screen (call only for plottable points).
ImVec2 ScreenPoint(const PlotMapping& map, const PlotSeries& s, int i,
                   const LinePlotOptions& options) {
  return ImVec2(map.ScreenX(SeriesX(s, i)),
                map.ScreenY(ScaleForward(options.y_scale, s.ys[i], options.symlog_threshold)));
}

bool Visible(const PlotSeries& s, const LinePlotState& state, size_t k) {
  return !state.hidden[k] && s.count > 0 && s.ys != nullptr;
}

// The legend row: the y label sits in the top-left corner and the legend follows it.
std::vector<LegendItem> LayoutLinePlotLegend(const WidgetLayout& layout,
                                             const LinePlotOptions& options,
                                             const std::vector<std::string>& names) {
  float legend_x = layout.area.min.x;
  if (options.y_label != nullptr && options.y_label[0] != '\0') {
    legend_x = std::max(legend_x,
                        layout.frame.min.x + 4.0f + ImGui::CalcTextSize(options.y_label).x + 16.0f);
  }
  return LayoutLegend(ImVec2(legend_x, layout.frame.min.y + 2.0f), layout.area.max.x, names);
}

// A click on a legend entry shows or hides its series; true when one was clicked.
bool ToggleClickedSeries(const std::vector<LegendItem>& legend, bool hovered, const ImVec2& mouse,
                         LinePlotState* state) {
  bool clicked = false;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    for (const LegendItem& item : legend) {
      if (item.rect.Contains(mouse)) {
        state->hidden[item.series] = !state->hidden[item.series];
        clicked = true;
      }
    }
  }
  return clicked;
}

// Auto-fit: x over every visible series, y over its plottable values with a 6 % margin.
void FitToData(const std::vector<PlotSeries>& series, const LinePlotOptions& options,
               LinePlotState* state) {
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  double y_lo = x_lo, y_hi = -x_lo;
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    if (!Visible(s, *state, k)) continue;
    x_lo = std::min(x_lo, SeriesX(s, 0));
    x_hi = std::max(x_hi, SeriesX(s, s.count - 1));
    for (int i = 0; i < s.count; ++i) {
      if (!Plottable(options.y_scale, s.ys[i])) continue;
      const double c = ScaleForward(options.y_scale, s.ys[i], options.symlog_threshold);
      y_lo = std::min(y_lo, c);
      y_hi = std::max(y_hi, c);
    }
  }
  if (!std::isfinite(x_lo)) x_lo = 0.0, x_hi = 1.0;
  if (!std::isfinite(y_lo)) y_lo = 0.0, y_hi = 1.0;
  if (x_hi - x_lo <= 0.0) x_hi = x_lo + 1.0;
  if (y_hi - y_lo <= 1e-12) y_lo -= 0.5, y_hi += 0.5;
  const double pad = 0.06 * (y_hi - y_lo);
  state->x_min = x_lo;
  state->x_max = x_hi;
  state->y_min = y_lo - pad;
  state->y_max = y_hi + pad;
}

// What the mouse does to a line plot this frame, measured against the mapping it was drawn
// with last frame.
struct PlotInput {
  bool hovered = false, active = false, legend_clicked = false;
  ImVec2 mouse;
};

// The wheel zooms about the mouse (Ctrl: x only); a double-click returns to auto-fit.
void ZoomAboutMouse(const PlotInput& input, const PlotMapping& map, LinePlotState* state) {
  const ImGuiIO& io = ImGui::GetIO();
  if (input.hovered && map.area.Contains(input.mouse) && io.MouseWheel != 0.0f) {
    const double factor = std::pow(0.85, io.MouseWheel);
    const double mx = map.DataX(input.mouse.x), my = map.DataY(input.mouse.y);
    state->x_min = mx + (state->x_min - mx) * factor;
    state->x_max = mx + (state->x_max - mx) * factor;
    if (!io.KeyCtrl) {
      state->y_min = my + (state->y_min - my) * factor;
      state->y_max = my + (state->y_max - my) * factor;
    }
    state->auto_fit = false;
  }
  if (input.hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) state->auto_fit = true;
}

void SetCursor(int value, int* cursor, LinePlotResult* result) {
  if (value == *cursor) return;
  *cursor = value;
  result->cursor_changed = true;
}

// A drag that starts on the cursor line moves the cursor, any other drag pans, a click sets
// the cursor.
void DragCursorOrPan(const PlotInput& input, const PlotMapping& map, LinePlotState* state,
                     int* cursor, LinePlotResult* result) {
  const ImGuiIO& io = ImGui::GetIO();
  const bool in_area = map.area.Contains(input.mouse);
  const int mouse_iteration = static_cast<int>(std::lround(map.DataX(input.mouse.x)));
  if (ImGui::IsItemActivated() && cursor != nullptr && !input.legend_clicked && in_area &&
      std::abs(input.mouse.x - map.ScreenX(*cursor)) <= 5.0f) {
    state->dragging_cursor = true;
  }
  if (input.active && state->dragging_cursor && cursor != nullptr) {
    SetCursor(mouse_iteration, cursor, result);
  } else if (input.active && (ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
                              ImGui::IsMouseDragging(ImGuiMouseButton_Right))) {
    const double dx = -io.MouseDelta.x / map.area.width() * map.x_span;
    const double dy = io.MouseDelta.y / map.area.height() * map.y_span;
    state->x_min += dx, state->x_max += dx;
    state->y_min += dy, state->y_max += dy;
    if (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f) state->auto_fit = false;
  }
  if (ImGui::IsItemDeactivated()) {
    if (!state->dragging_cursor && cursor != nullptr && !input.legend_clicked && in_area &&
        io.MouseDragMaxDistanceSqr[0] < 9.0f && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
      SetCursor(mouse_iteration, cursor, result);
    }
    state->dragging_cursor = false;
  }
}

// The background, the axes with their grids and labels, and the legend.
void DrawPlotFrame(ImDrawList* draw_list, const WidgetLayout& layout, LinePlotState* plot,
                   const LinePlotOptions& options, const std::vector<LegendItem>& legend,
                   const std::vector<std::string>& names, const std::vector<ImU32>& colors) {
  const Rect& frame = layout.frame;
  const Rect& area = layout.area;
  draw_list->AddRectFilled(frame.min, frame.max, ImGui::GetColorU32(ImGuiCol_FrameBg), 3.0f);
  draw_list->AddRectFilled(area.min, area.max, ImGui::GetColorU32(ImGuiCol_WindowBg));
  const LinePlotState& state = *plot;
  plot->y_tick_labels =
      DrawYAxis(draw_list, area, state.y_min, state.y_max, options.y_scale, options.symlog_threshold);
  plot->x_tick_labels = DrawXAxis(draw_list, area, state.x_min, state.x_max, true, options.x_label);
  if (options.y_label != nullptr && options.y_label[0] != '\0') {
    draw_list->AddText(ImVec2(frame.min.x + 4.0f, frame.min.y + 3.0f),
                       ImGui::GetColorU32(ImGuiCol_Text), options.y_label);
  }
  DrawLegend(draw_list, legend, names, colors, state.hidden);
}

// The indices of series points in [begin, end) to draw: min/max-decimated per pixel column
// when there are more than two per column.
std::vector<int> PointsToDraw(const PlotSeries& s, int begin, int end, const PlotMapping& map,
                              const LinePlotOptions& options) {
  const int columns = std::max(1, static_cast<int>(map.area.width()));
  std::vector<int> indices;
  if (options.decimate && end - begin > 2 * columns) {
    const double offset = s.xs ? 0.0 : begin;
    indices = DecimateMinMax(s.xs ? s.xs + begin : nullptr, s.ys + begin, end - begin,
                             map.x_min - offset, map.x_max - offset, columns);
    for (int& i : indices) i += begin;
  } else {
    indices.resize(end - begin);
    for (int i = begin; i < end; ++i) indices[i - begin] = i;
  }
  return indices;
}

// One series' line (broken at unplottable points) and, when few enough points are visible,
// its accepted / rejected step markers. Returns the number of line vertices.
int DrawSeries(ImDrawList* draw_list, const PlotSeries& s, ImU32 color, const PlotMapping& map,
               const LinePlotOptions& options, float thickness = 1.5f) {
  const int begin = std::max(0, LowerBound(s, map.x_min) - 1);
  const int end = std::min(s.count, LowerBound(s, map.x_max) + 1);
  if (end <= begin) return 0;
  int drawn = 0;
  std::vector<ImVec2> polyline;
  const auto flush = [&]() {
    if (polyline.size() >= 2) {
      draw_list->AddPolyline(polyline.data(), static_cast<int>(polyline.size()), color,
                             ImDrawFlags_None, thickness);
    }
    drawn += static_cast<int>(polyline.size());
    polyline.clear();
  };
  for (int i : PointsToDraw(s, begin, end, map, options)) {
    if (Plottable(options.y_scale, s.ys[i])) {
      polyline.push_back(ScreenPoint(map, s, i, options));
    } else {
      flush();
    }
  }
  flush();
  if (options.markers && s.accepted != nullptr && end - begin <= options.max_markers) {
    for (int i = begin; i < end; ++i) {
      if (!Plottable(options.y_scale, s.ys[i])) continue;
      const ImVec2 p = ScreenPoint(map, s, i, options);
      if (s.accepted[i]) {
        draw_list->AddCircleFilled(p, 3.0f, color, 10);
      } else {
        DrawRejectedMarker(draw_list, p, 3.5f);
      }
    }
  }
  return drawn;
}

// The point nearest the mouse (within 12 px) among each visible series' points around the
// mouse's x, as (series, index) in the result.
void FindHoveredPoint(const std::vector<PlotSeries>& series, const LinePlotState& state,
                      const PlotMapping& map, const LinePlotOptions& options, const ImVec2& mouse,
                      LinePlotResult* result) {
  double best_distance = 12.0;
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    if (!Visible(s, state, k)) continue;
    const int centre = LowerBound(s, map.DataX(mouse.x));
    for (int i = std::max(0, centre - 2); i < std::min(s.count, centre + 2); ++i) {
      if (!Plottable(options.y_scale, s.ys[i])) continue;
      const ImVec2 p = ScreenPoint(map, s, i, options);
      const double dx = p.x - mouse.x, dy = p.y - mouse.y;
      const double d = std::sqrt(dx * dx + dy * dy);
      if (d < best_distance) {
        best_distance = d;
        result->hovered_series = static_cast<int>(k);
        result->hovered_index = i;
      }
    }
  }
}

// The iteration cursor: a vertical line with a triangle at the top.
void DrawCursor(ImDrawList* draw_list, const PlotMapping& map, int cursor) {
  const ImU32 yellow = IM_COL32(255, 220, 80, 255);
  const float x = std::floor(map.ScreenX(cursor)) + 0.5f;
  draw_list->AddLine(ImVec2(x, map.area.min.y), ImVec2(x, map.area.max.y), yellow, 1.5f);
  draw_list->AddTriangleFilled(ImVec2(x - 5.0f, map.area.min.y), ImVec2(x + 5.0f, map.area.min.y),
                               ImVec2(x, map.area.min.y + 7.0f), yellow);
}

void ShowPointTooltip(const PlotSeries& s, int i) {
  ImGui::BeginTooltip();
  ImGui::Text("%s", s.name.c_str());
  ImGui::Text("x = %.10g", SeriesX(s, i));
  ImGui::Text("y = %.10g", s.ys[i]);
  if (s.accepted != nullptr) ImGui::Text("%s step", s.accepted[i] ? "accepted" : "rejected");
  ImGui::EndTooltip();
}

}  // namespace

LinePlotResult LinePlot(const char* id, const std::vector<PlotSeries>& series,
                        const LinePlotOptions& options, LinePlotState* state, int* cursor) {
  LinePlotResult result;
  ImGui::PushID(id);
  const WidgetLayout layout = LayoutAtCursor(options.size, kTopMargin);
  ImGui::InvisibleButton("plot", layout.size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  PlotInput input;
  input.hovered = result.hovered = ImGui::IsItemHovered();
  input.active = ImGui::IsItemActive();
  input.mouse = ImGui::GetIO().MousePos;
  ImDrawList* draw_list = ImGui::GetWindowDrawList();

  state->hidden.resize(series.size(), false);
  std::vector<std::string> names;
  std::vector<ImU32> colors;
  for (const PlotSeries& s : series) {
    names.push_back(s.name);
    colors.push_back(s.color != 0 ? s.color : ColorForName(s.name));
  }
  const auto legend = options.legend ? LayoutLinePlotLegend(layout, options, names) : std::vector<LegendItem>();
  input.legend_clicked = ToggleClickedSeries(legend, input.hovered, input.mouse, state);
  if (state->auto_fit) FitToData(series, options, state);
  const PlotMapping before_input = MapVisibleRange(layout.area, *state);
  ZoomAboutMouse(input, before_input, state);
  DragCursorOrPan(input, before_input, state, cursor, &result);

  const PlotMapping map = MapVisibleRange(layout.area, *state);
  DrawPlotFrame(draw_list, layout, state, options, legend, names, colors);
  draw_list->PushClipRect(layout.area.min, layout.area.max, true);
  state->drawn_points = 0;
  const int lit = options.highlighted;
  for (size_t k = 0; k < series.size(); ++k) {
    if (!Visible(series[k], *state, k) || static_cast<int>(k) == lit) continue;
    // Under a highlighted series, the others at a third of their opacity.
    const ImU32 color = lit < 0 ? colors[k]
                                : (colors[k] & ~IM_COL32_A_MASK) | (((colors[k] >> IM_COL32_A_SHIFT) & 0xFF) / 3) << IM_COL32_A_SHIFT;
    state->drawn_points += DrawSeries(draw_list, series[k], color, map, options);
  }
  if (lit >= 0 && lit < static_cast<int>(series.size()) && Visible(series[lit], *state, lit)) {
    state->drawn_points += DrawSeries(draw_list, series[lit], colors[lit], map, options, 3.0f);
  }
  if (input.hovered && layout.area.Contains(input.mouse)) {
    FindHoveredPoint(series, *state, map, options, input.mouse, &result);
  }
  if (cursor != nullptr) DrawCursor(draw_list, map, *cursor);
  const PlotSeries* hovered_series =
      result.hovered_series >= 0 ? &series[result.hovered_series] : nullptr;
  if (hovered_series != nullptr) {
    draw_list->AddCircle(ScreenPoint(map, *hovered_series, result.hovered_index, options), 5.0f,
                         IM_COL32(255, 255, 255, 255), 12, 1.5f);
  }
  draw_list->PopClipRect();
  draw_list->AddRect(layout.area.min, layout.area.max, ImGui::GetColorU32(ImGuiCol_Border));
  if (hovered_series != nullptr) ShowPointTooltip(*hovered_series, result.hovered_index);
  ImGui::PopID();
  return result;
}

namespace {

// The y range of a bar chart, in axis coordinates, and where bars start: 0 on linear and
// symlog axes (which then include it), the floored lowest decade on log10.
struct BarRange {
  double lo = 0.0, hi = 1.0, base = 0.0;
};

BarRange BarAxisRange(const std::vector<Bar>& bars, const BarChartOptions& options) {
  BarRange range;
  double lo = 0.0, hi = 0.0;
  bool any = false;
  for (const Bar& bar : bars) {
    if (!Plottable(options.y_scale, bar.value)) continue;
    const double c = ScaleForward(options.y_scale, bar.value, options.symlog_threshold);
    if (!any) lo = hi = c;
    lo = std::min(lo, c), hi = std::max(hi, c);
    any = true;
  }
  if (options.y_scale != AxisScale::kLog10) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  else lo = std::floor(lo);
  if (hi - lo <= 1e-12) hi = lo + 1.0;
  hi += 0.05 * (hi - lo);
  range.lo = lo;
  range.hi = hi;
  range.base = options.y_scale == AxisScale::kLog10 ? lo : 0.0;
  return range;
}

// The bars' terms in order of first appearance.
std::vector<std::string> TermsInOrder(const std::vector<Bar>& bars) {
  std::vector<std::string> terms;
  for (const Bar& bar : bars) {
    if (std::find(terms.begin(), terms.end(), bar.term) == terms.end()) terms.push_back(bar.term);
  }
  return terms;
}

// Which of `count` equal slots across the area the mouse is over, or -1.
int SlotUnderMouse(bool hovered, const Rect& area, const ImVec2& mouse, int count) {
  if (!hovered || !area.Contains(mouse) || count <= 0) return -1;
  const float slot = area.width() / static_cast<float>(count);
  return std::clamp(static_cast<int>((mouse.x - area.min.x) / slot), 0, count - 1);
}

// One bar a slot, coloured by term, gaps between wide bars; the hovered one outlined.
void DrawBars(ImDrawList* draw_list, const Rect& area, const std::vector<Bar>& bars,
              const BarChartOptions& options, const BarRange& range, int hovered_bar) {
  const auto screen_y = [&](double c) {
    return static_cast<float>(area.max.y - (c - range.lo) / (range.hi - range.lo) * area.height());
  };
  const float slot = bars.empty() ? 1.0f : area.width() / static_cast<float>(bars.size());
  const float gap = slot > 4.0f ? std::max(1.0f, 0.15f * slot) : 0.0f;
  for (size_t i = 0; i < bars.size(); ++i) {
    const Bar& bar = bars[i];
    if (!Plottable(options.y_scale, bar.value)) continue;
    const float x0 = std::floor(area.min.x + i * slot + 0.5f * gap);
    const float x1 = std::max(x0 + 1.0f, std::floor(area.min.x + (i + 1) * slot - 0.5f * gap));
    float y0 = screen_y(ScaleForward(options.y_scale, bar.value, options.symlog_threshold));
    float y1 = screen_y(range.base);
    if (y0 > y1) std::swap(y0, y1);
    draw_list->AddRectFilled(ImVec2(x0, y0), ImVec2(x1, y1), ColorForName(bar.term));
    if (static_cast<int>(i) == hovered_bar) {
      draw_list->AddRect(ImVec2(x0 - 1, y0 - 1), ImVec2(x1 + 1, y1 + 1),
                         IM_COL32(255, 255, 255, 255), 0.0f, 0, 1.5f);
    }
  }
}

void ShowBarTooltip(const Bar& bar, int index) {
  std::string components;
  for (const auto& c : bar.components) components += (components.empty() ? "" : ", ") + c;
  ImGui::BeginTooltip();
  ImGui::Text("#%d  %s: %s", index, bar.term.c_str(), bar.constraint.c_str());
  if (!components.empty()) ImGui::Text("%s", components.c_str());
  ImGui::Text("cost = %.10g", bar.value);
  ImGui::EndTooltip();
}

}  // namespace

int BarChart(const char* id, const std::vector<Bar>& bars, const BarChartOptions& options) {
  ImGui::PushID(id);
  const WidgetLayout layout = LayoutAtCursor(options.size, kTopMargin);
  const Rect& area = layout.area;
  ImGui::InvisibleButton("bars", layout.size);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* draw_list = ImGui::GetWindowDrawList();
  const BarRange range = BarAxisRange(bars, options);
  const std::vector<std::string> terms = TermsInOrder(bars);
  std::vector<ImU32> term_colors;
  for (const auto& term : terms) term_colors.push_back(ColorForName(term));

  draw_list->AddRectFilled(layout.frame.min, layout.frame.max,
                           ImGui::GetColorU32(ImGuiCol_FrameBg), 3.0f);
  draw_list->AddRectFilled(area.min, area.max, ImGui::GetColorU32(ImGuiCol_WindowBg));
  DrawYAxis(draw_list, area, range.lo, range.hi, options.y_scale, options.symlog_threshold);
  DrawLegend(draw_list,
             LayoutLegend(ImVec2(area.min.x, layout.frame.min.y + 2.0f), area.max.x, terms),
             terms, term_colors, {});
  const int hovered_bar = SlotUnderMouse(hovered, area, ImGui::GetIO().MousePos,
                                         static_cast<int>(bars.size()));
  const int lit = hovered_bar >= 0 ? hovered_bar
                  : options.highlighted < static_cast<int>(bars.size()) ? options.highlighted
                                                                        : -1;
  DrawBars(draw_list, area, bars, options, range, lit);
  draw_list->AddRect(area.min, area.max, ImGui::GetColorU32(ImGuiCol_Border));
  DrawAxisLabelBelow(draw_list, area, "residual block");
  if (hovered_bar >= 0) ShowBarTooltip(bars[hovered_bar], hovered_bar);
  ImGui::PopID();
  return hovered_bar;
}

std::vector<int> HistogramCounts(const std::vector<double>& values, int bins, double lo,
                                 double hi) {
  std::vector<int> counts(std::max(0, bins), 0);
  if (bins <= 0) return counts;
  const double span = hi - lo;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    int bin = span > 0.0 ? static_cast<int>(std::floor((v - lo) / span * bins)) : 0;
    ++counts[std::clamp(bin, 0, bins - 1)];
  }
  return counts;
}

int Histogram(const char* id, const std::vector<double>& values, const HistogramOptions& options) {
  ImGui::PushID(id);
  const WidgetLayout layout = LayoutAtCursor(options.size, 8.0f);
  const ImVec2 size = layout.size;
  const Rect& frame = layout.frame;
  const Rect& area = layout.area;
  ImGui::InvisibleButton("histogram", size);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* draw_list = ImGui::GetWindowDrawList();
  const ImVec2 mouse = ImGui::GetIO().MousePos;

  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  if (hi - lo <= 0.0) hi = lo + 1.0;
  const int bins = std::max(1, options.bins);
  const std::vector<int> counts = HistogramCounts(values, bins, lo, hi);
  const int peak = std::max(1, *std::max_element(counts.begin(), counts.end()));
  const double top = 1.08 * peak;

  draw_list->AddRectFilled(frame.min, frame.max, ImGui::GetColorU32(ImGuiCol_FrameBg), 3.0f);
  draw_list->AddRectFilled(area.min, area.max, ImGui::GetColorU32(ImGuiCol_WindowBg));
  DrawYAxis(draw_list, area, 0.0, top, AxisScale::kLinear, 1.0);
  DrawXAxis(draw_list, area, lo, hi, false, nullptr);
  const float slot = area.width() / bins;
  const int hovered_bin = SlotUnderMouse(hovered, area, mouse, bins);
  for (int b = 0; b < bins; ++b) {
    const float x0 = std::floor(area.min.x + b * slot);
    const float x1 = std::floor(area.min.x + (b + 1) * slot);
    const float y0 = static_cast<float>(area.max.y - counts[b] / top * area.height());
    draw_list->AddRectFilled(ImVec2(x0, y0), ImVec2(std::max(x0 + 1.0f, x1 - 1.0f), area.max.y),
                             b == hovered_bin ? IM_COL32(255, 220, 80, 255) : options.color);
  }
  draw_list->AddRect(area.min, area.max, ImGui::GetColorU32(ImGuiCol_Border));
  if (hovered_bin >= 0) {
    const double b0 = lo + (hi - lo) * hovered_bin / bins;
    const double b1 = lo + (hi - lo) * (hovered_bin + 1) / bins;
    ImGui::BeginTooltip();
    ImGui::Text("[%.6g, %.6g): %d", b0, b1, counts[hovered_bin]);
    ImGui::EndTooltip();
  }
  ImGui::PopID();
  return hovered_bin;
}

}  // namespace viewaware::viz
