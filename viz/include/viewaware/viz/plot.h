// Plot widgets on ImDrawList (ImPlot is not packaged for Debian 12): a multi-series line
// plot with linear, log10 and symlog y axes, auto-fit, wheel zoom, drag pan, a legend that
// toggles series, hover values, a draggable iteration cursor and accepted/rejected markers,
// decimated min/max per pixel column; a bar chart of residual blocks; a histogram.
// All UI state lives in structs owned by the caller.
#pragma once

#include <imgui.h>

#include <cstdint>
#include <string>
#include <vector>

namespace viewaware::viz {

enum class AxisScale { kLinear, kLog10, kSymlog };
const char* ToString(AxisScale scale);  // "linear", "log10", "symlog"
bool AxisScaleFromString(const std::string& name, AxisScale* scale);

// Value -> axis coordinate. log10: log10(max(v, 1e-300)). symlog: sign(v) log10(1 + |v|/c)
// with c = `linear_threshold` (linear near 0, logarithmic far from it). And back.
double ScaleForward(AxisScale scale, double value, double linear_threshold = 1.0);
double ScaleInverse(AxisScale scale, double coordinate, double linear_threshold = 1.0);

// The ticks of a symlog axis whose coordinates span [lo, hi], as data values in ascending
// order: 0 and ±c·10^k (c = `linear_threshold`) that fall inside, every n-th decade when there
// are more than `target`; where fewer than two fall inside, also 2 and 5 times those; where
// still fewer (a range within a decade, far from 0), evenly spaced round values.
std::vector<double> SymlogTicks(double lo, double hi, double linear_threshold, int target);

// Indices kept by min/max decimation of points sorted by x: per pixel column of the x range
// [x_min, x_max] split into `columns`, the first, the minimum, the maximum and the last
// point of that column, in index order, without repeats. At most 4 per column.
std::vector<int> DecimateMinMax(const double* xs, const double* ys, int count, double x_min,
                                double x_max, int columns);

struct PlotSeries {
  std::string name;
  const double* xs = nullptr;           // nullptr: x = index; else sorted ascending
  const double* ys = nullptr;           // not owned; NaN = a gap
  int count = 0;
  ImU32 color = 0;                      // 0: ColorForName(name)
  const std::uint8_t* accepted = nullptr;  // per point: 1 filled marker, 0 red x; nullptr: none
};

struct LinePlotOptions {
  ImVec2 size = ImVec2(-1.0f, 260.0f);  // -1: the available width
  AxisScale y_scale = AxisScale::kLinear;
  double symlog_threshold = 1.0;        // c of ScaleForward
  bool decimate = true;                 // min/max per pixel column; false draws every point
  bool markers = true;                  // accepted/rejected markers when few enough points
  int max_markers = 400;                // markers are drawn when the visible span has fewer
  const char* x_label = "iteration";
  const char* y_label = "";
  bool legend = true;                   // false: the caller names the series (e.g. a list beside)
  int highlighted = -1;                 // a series drawn wider, on top, the others dimmed
};

struct LinePlotState {
  bool auto_fit = true;                 // refit to the data each frame until zoomed/panned
  double x_min = 0.0, x_max = 1.0;      // visible range, data units
  double y_min = 0.0, y_max = 1.0;      // visible range, axis coordinates (after scaling)
  std::vector<bool> hidden;             // per series, toggled by clicking the legend
  bool dragging_cursor = false;
  int drawn_points = 0;                 // output: line vertices emitted last frame
  std::vector<std::string> x_tick_labels, y_tick_labels;  // output: the axes' labels last frame
};

struct LinePlotResult {
  bool hovered = false;
  bool cursor_changed = false;
  int hovered_series = -1;              // nearest point under the mouse, for the tooltip
  int hovered_index = -1;
};

// `cursor` (may be null) is the current iteration: drawn as a vertical line, set by a click,
// moved by dragging. Double-click returns to auto-fit.
LinePlotResult LinePlot(const char* id, const std::vector<PlotSeries>& series,
                        const LinePlotOptions& options, LinePlotState* state, int* cursor);

struct Bar {
  double value = 0.0;
  std::string term;                     // colour key, e.g. "fit", "unary", "pair"
  std::string constraint;               // e.g. "Symmetry"
  std::vector<std::string> components;  // e.g. {"front_leg#1", "front_leg#2"}
};

struct BarChartOptions {
  ImVec2 size = ImVec2(-1.0f, 200.0f);
  AxisScale y_scale = AxisScale::kLinear;
  double symlog_threshold = 1.0;
  int highlighted = -1;  // a bar drawn as hovered while the mouse is elsewhere (a tour step)
};

// One bar per residual block, coloured by term, with a legend of terms. Hover names the
// constraint and components. Returns the hovered bar or -1.
int BarChart(const char* id, const std::vector<Bar>& bars, const BarChartOptions& options);

// Counts of `values` in `bins` equal bins over [lo, hi]; values outside are clamped in.
std::vector<int> HistogramCounts(const std::vector<double>& values, int bins, double lo,
                                 double hi);

struct HistogramOptions {
  ImVec2 size = ImVec2(-1.0f, 160.0f);
  int bins = 20;
  ImU32 color = IM_COL32(90, 160, 230, 255);
};

// Returns the hovered bin or -1.
int Histogram(const char* id, const std::vector<double>& values, const HistogramOptions& options);

}  // namespace viewaware::viz
