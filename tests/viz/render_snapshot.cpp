// Snapshot tests (ctest label "snapshot"): each scene is rendered on osmesa and compared with
// its golden in captures/ (UPDATE_SNAPSHOTS=1 rewrites the goldens), then rendered on egl and
// compared with the same osmesa golden.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>

#include "chair_fixture.h"
#include "viewaware/viz/image_view.h"
#include "viewaware/viz/plot.h"

namespace viewaware::viz {
namespace {

using testing::Rig;

// --- the scenes --------------------------------------------------------------------------

struct OverlayResult {
  Image pixels;
  int picked = -1;
  std::string picked_name;
};

OverlayResult RenderOverlay(Rig* rig) {
  const Camera camera = testing::ChairCamera();
  const Image photo = testing::ChairPhoto(camera);
  std::vector<testing::ChairPart> parts;
  const auto polygons = testing::ChairPolygons(camera, &parts);
  ImageTexture texture;
  texture.Upload(photo);
  // The view is fixed by the window's content rectangle; the mouse rests on the seat.
  const ImageView view = ImageView::Fit(photo.width, photo.height, {8.0, 8.0}, {624.0, 464.0});
  const Eigen::Vector2d seat_top = camera.Project({0.1, -0.1, 0.475});
  const Eigen::Vector2d mouse = view.ScreenFromImage(seat_top);
  InputState input;
  input.mouse_x = static_cast<float>(mouse.x());
  input.mouse_y = static_cast<float>(mouse.y());
  OverlayResult result;
  result.pixels = rig->RenderWindow(3, input, [&]() {
    ImDrawList* draw_list = ImGui::GetWindowDrawList();
    const ImVec2 io_mouse = ImGui::GetIO().MousePos;
    result.picked = PickPolygon(polygons, view.ImageFromScreen({io_mouse.x, io_mouse.y}));
    OverlayStyle style;
    DrawImage(draw_list, view, texture);
    DrawComponentPolygons(draw_list, view, polygons, style, result.picked);
    for (const auto& part : parts) {
      DrawProjectedCuboid(draw_list, view, camera, part.cuboid, IM_COL32(255, 255, 255, 230),
                          OverlayStyle{1.5f, 0.0f, 5.0f, 4.0f});
    }
    const auto seat = std::find_if(parts.begin(), parts.end(),
                                   [](const auto& p) { return p.type == "seat"; });
    DrawHexagon(draw_list, view, testing::Silhouette(camera, seat->cuboid),
                IM_COL32(255, 235, 60, 255), style);
    std::vector<Eigen::Vector2d> contacts;
    for (const auto& part : parts) {
      if (part.type.find("leg") != std::string::npos) {
        contacts.push_back(camera.Project(part.cuboid.center + Eigen::Vector3d(0, 0, 0.2125)));
      }
    }
    DrawPoints(draw_list, view, contacts, IM_COL32(255, 80, 200, 255), style);
    DrawCoordinateFrame(draw_list, view, camera.Project(Eigen::Vector3d::Zero()),
                        {camera.Project({0.35, 0, 0}), camera.Project({0, 0.35, 0}),
                         camera.Project({0, 0, 0.35})},
                        style);
    DrawLabel(draw_list, view, {12.0, 10.0}, "chair (hand-made cuboids)",
              IM_COL32(255, 255, 255, 255));
  });
  if (result.picked >= 0) result.picked_name = polygons[result.picked].label;
  return result;
}

Image RenderScene3d(Rig* rig) {
  const Camera camera = testing::ChairCamera();
  const Image photo = testing::ChairPhoto(camera);
  rig->context->MakeCurrent();
  Scene3dRenderer renderer;
  Scene3dOptions options;
  options.frustum_depth = 0.8;
  renderer.Render(testing::ChairScene(camera, &photo), testing::ChairOrbit(), 640, 480, options);
  return renderer.Capture();
}

struct PlotData {
  std::vector<double> cost, fit, pair;
  std::vector<std::uint8_t> accepted;
};

PlotData MakePlotData() {
  PlotData data;
  for (int i = 0; i < 60; ++i) {
    const bool rejected = i % 7 == 3;
    const double base = 5e3 * std::exp(-0.16 * i) + 0.8;
    data.cost.push_back(rejected ? base * 2.5 : base);
    data.fit.push_back(0.7 * base);
    data.pair.push_back(40.0 * std::exp(-0.05 * i) + 0.05 * (i % 5));
    data.accepted.push_back(rejected ? 0 : 1);
  }
  return data;
}

Image RenderPlot(Rig* rig) {
  const PlotData data = MakePlotData();
  LinePlotState state;
  int cursor = 23;
  return rig->RenderWindow(3, InputState{}, [&]() {
    std::vector<PlotSeries> series(3);
    series[0] = {"cost", nullptr, data.cost.data(), 60, 0, data.accepted.data()};
    series[1] = {"fit", nullptr, data.fit.data(), 60, 0, nullptr};
    series[2] = {"pair", nullptr, data.pair.data(), 60, 0, nullptr};
    LinePlotOptions options;
    options.size = ImVec2(-1.0f, -1.0f);
    options.y_scale = AxisScale::kLog10;
    options.y_label = "cost (log10)";
    LinePlot("costs", series, options, &state, &cursor);
  });
}

std::vector<Bar> MakeBars() {
  std::vector<Bar> bars;
  const char* legs[4] = {"front_leg#1", "front_leg#2", "back_leg#1", "back_leg#2"};
  for (int i = 0; i < 6; ++i) bars.push_back({30.0 / (i + 1), "fit", "fit", {legs[i % 4]}});
  for (int i = 0; i < 4; ++i) bars.push_back({4.0 + i, "unary", "OnGround", {legs[i]}});
  bars.push_back({12.0, "pair", "Symmetry", {"front_leg#1", "front_leg#2"}});
  bars.push_back({9.0, "pair", "Symmetry", {"back_leg#1", "back_leg#2"}});
  bars.push_back({6.5, "pair", "On", {"seat#1", "front_leg#1"}});
  bars.push_back({2.0, "pair", "Side", {"back#1", "seat#1"}});
  return bars;
}

Image RenderBars(Rig* rig, int* hovered) {
  const std::vector<Bar> bars = MakeBars();
  std::vector<double> values;
  for (int i = 0; i < 500; ++i) values.push_back(std::sin(i * 0.37) * std::cos(i * 0.11) * 3.0);
  // The chart starts at the window padding (8, 8); its plot area at x = 8 + 62 and is
  // 640 - 16 - 62 - 10 = 552 wide: bar 10 (the first "pair") is centred at 70 + 10.5 * 552/14.
  InputState input;
  input.mouse_x = 70.0f + 10.5f * 552.0f / 14.0f;
  input.mouse_y = 150.0f;
  return rig->RenderWindow(3, input, [&]() {
    BarChartOptions options;
    options.size = ImVec2(-1.0f, 240.0f);
    *hovered = BarChart("residuals", bars, options);
    HistogramOptions histogram;
    histogram.size = ImVec2(-1.0f, -1.0f);
    histogram.bins = 24;
    Histogram("values", values, histogram);
  });
}

// --- the tests ---------------------------------------------------------------------------

void Check(const std::string& name, const Image& pixels, Rig* rig, bool allow_update) {
  const CompareResult result = CheckSnapshot(name, pixels, rig->Snapshot(allow_update));
  INFO(result.message);
  MESSAGE(result.message);
  CHECK(result.passed);
}

// Opens egl, or says why it cannot and returns false (the test then passes as skipped).
bool OpenEgl(Rig* rig, int width, int height) {
  std::string why;
  if (rig->Open("egl", width, height, &why)) return true;
  MESSAGE("skipped: EGL surfaceless is unavailable: " << why);
  return false;
}

TEST_CASE("snapshot: image overlay on osmesa") {
  Rig rig;
  std::string why;
  REQUIRE_MESSAGE(rig.Open("osmesa", 640, 480, &why), why);
  const OverlayResult result = RenderOverlay(&rig);
  CHECK(result.picked_name == "seat#1");
  Check("overlay", result.pixels, &rig, true);
}

TEST_CASE("snapshot: image overlay on egl matches the osmesa golden") {
  Rig rig;
  if (!OpenEgl(&rig, 640, 480)) return;
  Check("overlay", RenderOverlay(&rig).pixels, &rig, false);
}

TEST_CASE("snapshot: 3D view of the chair on osmesa") {
  Rig rig;
  std::string why;
  REQUIRE_MESSAGE(rig.Open("osmesa", 640, 480, &why), why);
  Check("scene3d_chair", RenderScene3d(&rig), &rig, true);
}

TEST_CASE("snapshot: 3D view of the chair on egl matches the osmesa golden") {
  Rig rig;
  if (!OpenEgl(&rig, 640, 480)) return;
  Check("scene3d_chair", RenderScene3d(&rig), &rig, false);
}

TEST_CASE("snapshot: log-axis line plot with cursor on osmesa") {
  Rig rig;
  std::string why;
  REQUIRE_MESSAGE(rig.Open("osmesa", 640, 360, &why), why);
  Check("plot_log_cursor", RenderPlot(&rig), &rig, true);
}

TEST_CASE("snapshot: log-axis line plot with cursor on egl matches the osmesa golden") {
  Rig rig;
  if (!OpenEgl(&rig, 640, 360)) return;
  Check("plot_log_cursor", RenderPlot(&rig), &rig, false);
}

TEST_CASE("snapshot: residual bar chart and histogram on osmesa") {
  Rig rig;
  std::string why;
  REQUIRE_MESSAGE(rig.Open("osmesa", 640, 420, &why), why);
  int hovered = -1;
  const Image pixels = RenderBars(&rig, &hovered);
  CHECK(hovered == 10);
  Check("bar_chart", pixels, &rig, true);
}

TEST_CASE("snapshot: residual bar chart on egl matches the osmesa golden") {
  Rig rig;
  if (!OpenEgl(&rig, 640, 420)) return;
  int hovered = -1;
  Check("bar_chart", RenderBars(&rig, &hovered), &rig, false);
}

// In a window the GLFW backend feeds real input, so this uses a scene that takes none.
TEST_CASE("snapshot: log-axis line plot in a glfw window matches the osmesa golden") {
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || display[0] == '\0') {
    MESSAGE("skipped: DISPLAY is not set (run under Xvfb to check the window path)");
    return;
  }
  Rig rig;
  std::string why;
  REQUIRE_MESSAGE(rig.Open("glfw", 640, 360, &why), why);
  const Image pixels = RenderPlot(&rig);
  REQUIRE(pixels.width == 640);
  Check("plot_log_cursor", pixels, &rig, false);
}

TEST_CASE("snapshot: two contexts in one process render the same pixels") {
  // glad is reloaded and ImGui's GL backend initialised per context.
  Rig osmesa;
  std::string why;
  REQUIRE_MESSAGE(osmesa.Open("osmesa", 640, 360, &why), why);
  const Image first = RenderPlot(&osmesa);
  Rig egl;
  if (!OpenEgl(&egl, 640, 360)) return;
  const Image second = RenderPlot(&egl);
  const Image again = RenderPlot(&osmesa);
  CHECK(CompareImages(first, again, CompareOptions{0, 0.0}).passed);
  const CompareResult across = CompareImages(first, second, CompareOptions{});
  INFO(across.message);
  CHECK(across.passed);
}

}  // namespace
}  // namespace viewaware::viz
