// The plot widgets driven through ImGui frames without a GL context (the font atlas is built
// on the CPU; nothing is rendered), to check their interaction and decimation.
#include <doctest/doctest.h>
#include <imgui.h>

#include <cmath>
#include <functional>

#include "viewaware/viz/plot.h"

namespace viewaware::viz {
namespace {

struct HeadlessImGui {
  ImGuiContext* context = ImGui::CreateContext();
  HeadlessImGui() {
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(800, 400);
    io.DeltaTime = 1.0f / 60.0f;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  ~HeadlessImGui() { ImGui::DestroyContext(context); }

  // One frame with the mouse at (x, y), the left button as given; `draw` inside a window at
  // (0, 0) filling the display.
  void Frame(float x, float y, bool down, const std::function<void()>& draw) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(x, y);
    io.MouseDown[0] = down;
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(io.DisplaySize);
    ImGui::Begin("w", nullptr, ImGuiWindowFlags_NoDecoration);
    draw();
    ImGui::End();
    ImGui::EndFrame();
  }
};

TEST_CASE("a line plot of 100 000 points draws at most 4 vertices per pixel column") {
  HeadlessImGui imgui;
  std::vector<double> ys(100000);
  for (int i = 0; i < 100000; ++i) ys[i] = 1.0 + (i % 101);
  LinePlotState state;
  LinePlotOptions options;
  options.size = ImVec2(-1, 300);
  const std::vector<PlotSeries> series = {{"cost", nullptr, ys.data(), 100000, 0, nullptr}};
  imgui.Frame(-1, -1, false, [&] { LinePlot("p", series, options, &state, nullptr); });
  const int plot_width = 800 - 16 - 62 - 10;
  CHECK(state.drawn_points > 0);
  CHECK(state.drawn_points <= 4 * plot_width);
  options.decimate = false;
  imgui.Frame(-1, -1, false, [&] { LinePlot("p", series, options, &state, nullptr); });
  CHECK(state.drawn_points == 100000);
}

TEST_CASE("a click in the plot sets the cursor, a click on the legend toggles a series") {
  HeadlessImGui imgui;
  std::vector<double> a(101), b(101);
  for (int i = 0; i <= 100; ++i) a[i] = i, b[i] = 100 - i;
  const std::vector<PlotSeries> series = {{"a", nullptr, a.data(), 101, 0, nullptr},
                                          {"b", nullptr, b.data(), 101, 0, nullptr}};
  LinePlotState state;
  LinePlotOptions options;
  options.size = ImVec2(-1, 300);
  int cursor = 0;
  LinePlotResult result;
  const auto frame = [&](float x, float y, bool down) {
    imgui.Frame(x, y, down, [&] { result = LinePlot("p", series, options, &state, &cursor); });
  };
  // Plot area: x from 8 + 62 = 70 to 800 - 8 - 10 = 782; x range 0..100 when fitted.
  const float x_of_40 = 70.0f + 0.40f * 712.0f;
  frame(x_of_40, 150, false);
  frame(x_of_40, 150, false);
  frame(x_of_40, 150, true);
  frame(x_of_40, 150, false);
  CHECK(cursor == 40);
  // Dragging from the cursor line moves it.
  frame(x_of_40, 150, true);
  frame(70.0f + 0.55f * 712.0f, 150, true);
  CHECK(cursor == 55);
  frame(70.0f + 0.55f * 712.0f, 150, false);
  // Legend: the first entry starts at the plot area's left edge, one row above it.
  frame(75, 16, false);
  frame(75, 16, true);
  frame(75, 16, false);
  REQUIRE(state.hidden.size() == 2);
  CHECK(state.hidden[0]);
  CHECK_FALSE(state.hidden[1]);
  CHECK(cursor == 55);  // the legend click did not move the cursor
}

TEST_CASE("a wheel zoom keeps the point under the mouse there, in that very frame") {
  HeadlessImGui imgui;
  std::vector<double> ys(101);
  for (int i = 0; i <= 100; ++i) ys[i] = i;
  const std::vector<PlotSeries> series = {{"cost", nullptr, ys.data(), 101, 0, nullptr}};
  LinePlotState state;
  LinePlotOptions options;
  options.size = ImVec2(-1, 300);
  LinePlotResult result;
  // Fitted: x 0..100 over the area's 712 px from x = 70, y -6..106 over its 246 px up from
  // y = 274; point 40 is at (354.8, 172.96).
  const ImVec2 point_40(70.0f + 0.40f * 712.0f, 274.0f - 46.0f / 112.0f * 246.0f);
  for (int f = 0; f < 2; ++f) {
    imgui.Frame(point_40.x, point_40.y, false,
                [&] { result = LinePlot("p", series, options, &state, nullptr); });
  }
  REQUIRE(result.hovered_index == 40);
  ImGui::GetIO().MouseWheel = 3.0f;
  imgui.Frame(point_40.x, point_40.y, false,
              [&] { result = LinePlot("p", series, options, &state, nullptr); });
  CHECK_FALSE(state.auto_fit);
  // ImGui floors the mouse position: the zoom is about x = 100 * (354 - 70) / 712.
  const double fraction = (std::floor(point_40.x) - 70.0) / 712.0;
  CHECK(state.x_max - state.x_min == doctest::Approx(100.0 * std::pow(0.85, 3.0)));
  CHECK(state.x_min + fraction * (state.x_max - state.x_min) == doctest::Approx(100.0 * fraction));
  CHECK(result.hovered_series == 0);
  CHECK(result.hovered_index == 40);
}

TEST_CASE("hovering a bar returns its index") {
  HeadlessImGui imgui;
  const std::vector<Bar> bars = {{1.0, "fit", "fit", {"seat#1"}},
                                 {2.0, "pair", "On", {"seat#1", "back#1"}},
                                 {3.0, "unary", "OnGround", {"front_leg#1"}},
                                 {4.0, "pair", "Symmetry", {"front_leg#1", "front_leg#2"}}};
  int hovered = -1;
  const float slot = (800 - 16 - 62 - 10) / 4.0f;
  for (int f = 0; f < 3; ++f) {
    imgui.Frame(70.0f + 2.5f * slot, 120, false,
                [&] { hovered = BarChart("b", bars, BarChartOptions{}); });
  }
  CHECK(hovered == 2);
}

}  // namespace
}  // namespace viewaware::viz
