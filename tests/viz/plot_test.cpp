#include "viewaware/viz/plot.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

namespace viewaware::viz {
namespace {

TEST_CASE("decimation keeps the first, min, max and last point of each pixel column") {
  // Two columns over x in [0, 12): indices 0..5 and 6..11.
  const std::vector<double> ys = {5, 1, 9, 3, 4, 2, 7, 7.5, 0, 8, 6, 6.5};
  const auto kept = DecimateMinMax(nullptr, ys.data(), 12, 0.0, 12.0, 2);
  CHECK(kept == std::vector<int>{0, 1, 2, 5, 6, 8, 9, 11});
}

TEST_CASE("decimation does not repeat a point that is both first and min") {
  const std::vector<double> xs = {0.0, 0.1, 0.2, 5.0};
  const std::vector<double> ys = {1.0, 2.0, 3.0, -1.0};
  // Column width 2.5: {0, 1, 2} then {3}.
  CHECK(DecimateMinMax(xs.data(), ys.data(), 4, 0.0, 5.0, 2) == std::vector<int>{0, 2, 3});
}

TEST_CASE("decimation of 100 000 points keeps at most 4 per column and every extreme") {
  std::vector<double> ys(100000);
  for (int i = 0; i < 100000; ++i) ys[i] = std::sin(i * 0.013) + 1e-3 * (i % 17);
  ys[54321] = 50.0;
  ys[7] = -50.0;
  const auto kept = DecimateMinMax(nullptr, ys.data(), 100000, 0.0, 100000.0, 800);
  CHECK(kept.size() <= 4 * 800);
  CHECK(std::find(kept.begin(), kept.end(), 54321) != kept.end());
  CHECK(std::find(kept.begin(), kept.end(), 7) != kept.end());
  CHECK(std::is_sorted(kept.begin(), kept.end()));
}

TEST_CASE("log10 and symlog map values as computed by hand") {
  CHECK(ScaleForward(AxisScale::kLog10, 1000.0) == doctest::Approx(3.0));
  CHECK(ScaleForward(AxisScale::kLog10, 0.01) == doctest::Approx(-2.0));
  CHECK(ScaleInverse(AxisScale::kLog10, -2.0) == doctest::Approx(0.01));
  CHECK(ScaleForward(AxisScale::kSymlog, 9.0, 1.0) == doctest::Approx(1.0));
  CHECK(ScaleForward(AxisScale::kSymlog, -99.0, 1.0) == doctest::Approx(-2.0));
  CHECK(ScaleForward(AxisScale::kSymlog, 0.0, 1.0) == 0.0);
  CHECK(ScaleForward(AxisScale::kSymlog, 90.0, 10.0) == doctest::Approx(1.0));
  CHECK(ScaleForward(AxisScale::kLinear, -3.5) == -3.5);
  for (double v : {-1e6, -3.0, -0.25, 0.0, 0.5, 7.0, 4e8}) {
    CHECK(ScaleInverse(AxisScale::kSymlog, ScaleForward(AxisScale::kSymlog, v, 2.0), 2.0) ==
          doctest::Approx(v));
  }
}

TEST_CASE("symlog ticks: 0 and the decades the range needs, round values within a decade") {
  const auto span = [](double v_lo, double v_hi, double c = 1.0) {
    return std::pair{ScaleForward(AxisScale::kSymlog, v_lo, c), ScaleForward(AxisScale::kSymlog, v_hi, c)};
  };
  auto [lo, hi] = span(-150.0, 2000.0);
  CHECK(SymlogTicks(lo, hi, 1.0, 8) == std::vector<double>{-100, -10, -1, 0, 1, 10, 100, 1000});
  // Too many decades for the room: every n-th one.
  std::tie(lo, hi) = span(-1e6, 1e6);
  CHECK(SymlogTicks(lo, hi, 1.0, 8) == std::vector<double>{-1e6, -1e3, -1, 0, 1, 1e3, 1e6});
  // The threshold scales the decades: c, 10c, ...
  std::tie(lo, hi) = span(0.0, 500.0, 2.0);
  CHECK(SymlogTicks(lo, hi, 2.0, 6) == std::vector<double>{0, 2, 20, 200});
  // One decade inside: its 2 and 5 multiples too.
  std::tie(lo, hi) = span(-600.0, -90.0);
  CHECK(SymlogTicks(lo, hi, 1.0, 6) == std::vector<double>{-500, -200, -100});
  // EM's cost -(ln P(O|theta) + ln P(theta)) from -1467 to -1000: no decade but -1000.
  std::tie(lo, hi) = span(-1500.0, -960.0);
  CHECK(SymlogTicks(lo, hi, 1.0, 6) == std::vector<double>{-1500, -1400, -1300, -1200, -1100, -1000});
  CHECK(SymlogTicks(1.0, 1.0, 1.0, 6).empty());
}

TEST_CASE("axis scales round-trip through their names") {
  for (AxisScale s : {AxisScale::kLinear, AxisScale::kLog10, AxisScale::kSymlog}) {
    AxisScale parsed;
    REQUIRE(AxisScaleFromString(ToString(s), &parsed));
    CHECK(parsed == s);
  }
  AxisScale parsed;
  CHECK_FALSE(AxisScaleFromString("log", &parsed));
}

TEST_CASE("histogram counts clamp values at the ends into the end bins") {
  const std::vector<double> values = {0.0, 0.1, 0.5, 0.99, 1.0, 2.0, -1.0, NAN};
  CHECK(HistogramCounts(values, 2, 0.0, 1.0) == std::vector<int>{3, 4});
}

}  // namespace
}  // namespace viewaware::viz
