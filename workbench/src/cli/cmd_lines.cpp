// viewaware lines PHOTO [--focal F] [--distortion K1,K2,P1,P2,K3] [--json]
// A photo's line segments grouped by vanishing point (viewaware/assist.h): what the workbench's
// annotate stage proposes as parallel lines and axis directions, and f from the orthogonal
// groups. --focal holds a known f; --distortion undistorts the segments' end points first (with
// --focal, else alternately with the f found, from 1.2 x the larger side, until it settles:
// 6 rounds at most). --json prints one object: {"image", "width", "height", "segments":
// [{"from", "to", "length_px", "support"}], "groups": [{"point_h", "point" (null at infinity),
// "segments", "weight", "rms_distance_px"}], "orthogonal_groups", "focal_px" (null: not
// determined), "focal_relative_sigma", "principal_point", "message"}; else a table on stdout.
// Exit 0 with a group or more, 1 with none, 2 bad input.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/distortion.h"
#include <nlohmann/json.hpp>

#include "viewaware/assist.h"
#include "viewaware/camera.h"
#include "viewaware/image.h"

namespace viewaware::cli {
namespace {

using nlohmann::ordered_json;

constexpr int kDistortionRounds = 6;

struct LinesArgs {
  std::string path;
  double focal = 0.0;  // 0: not given
  std::array<double, 5> distortion{};
  bool json = false;
};

std::vector<LineSegment> Undistorted(std::vector<LineSegment> segments, const Image& image,
                                     const std::array<double, 5>& distortion, double focal) {
  Camera camera;
  camera.focal = focal;
  camera.width = image.width;
  camera.height = image.height;
  camera.distortion = distortion;
  for (LineSegment& segment : segments) {
    segment.from = camera.Undistort(segment.from);
    segment.to = camera.Undistort(segment.to);
  }
  return segments;
}

// The grouping, after undistortion when asked (alternating with f when f is not given).
VanishingPoints Group(const LinesArgs& args, const Image& image,
                      std::vector<LineSegment>* segments) {
  VanishingPointOptions options;
  if (args.focal > 0.0) options.focal_px = args.focal;
  const std::vector<LineSegment> detected = *segments;
  const bool distorted = std::any_of(args.distortion.begin(), args.distortion.end(),
                                     [](double k) { return k != 0.0; });
  double focal = args.focal > 0.0 ? args.focal : 1.2 * std::max(image.width, image.height);
  VanishingPoints found;
  for (int round = 0; round < (distorted ? kDistortionRounds : 1); ++round) {
    if (distorted) *segments = Undistorted(detected, image, args.distortion, focal);
    found = GroupByVanishingPoint(*segments, image.width, image.height, options);
    if (!found.focal_px || args.focal > 0.0) break;
    const double change = std::abs(*found.focal_px / focal - 1.0);
    focal = *found.focal_px;
    if (change < 1e-3) break;
  }
  return found;
}

ordered_json PointJson(const Eigen::Vector2d& p) { return ordered_json::array({p.x(), p.y()}); }

ordered_json LinesJson(const LinesArgs& args, const Image& image,
                       const std::vector<LineSegment>& segments, const VanishingPoints& found) {
  ordered_json out;
  out["image"] = args.path;
  out["width"] = image.width;
  out["height"] = image.height;
  out["segments"] = ordered_json::array();
  for (const LineSegment& s : segments) {
    out["segments"].push_back({{"from", PointJson(s.from)},
                               {"to", PointJson(s.to)},
                               {"length_px", s.length_px},
                               {"support", s.support}});
  }
  out["groups"] = ordered_json::array();
  for (const VanishingPointGroup& g : found.groups) {
    const Eigen::Vector3d& v = g.point_h;
    const bool finite = std::abs(v.z()) > 1e-12;
    out["groups"].push_back(
        {{"point_h", ordered_json::array({v.x(), v.y(), v.z()})},
         {"point", finite ? PointJson(v.head<2>() / v.z()) : ordered_json(nullptr)},
         {"segments", g.segments},
         {"weight", g.weight},
         {"rms_distance_px", g.rms_distance_px}});
  }
  out["orthogonal_groups"] = found.orthogonal_groups;
  out["focal_px"] = found.focal_px ? ordered_json(*found.focal_px) : ordered_json(nullptr);
  out["focal_relative_sigma"] = found.focal_relative_sigma;
  out["principal_point"] = PointJson(found.principal_point);
  out["message"] = found.message;
  return out;
}

void PrintTable(const std::vector<LineSegment>& segments, const VanishingPoints& found) {
  std::printf("%zu segments; %s\n  group  segments  weight  rms px  vanishing point\n",
              segments.size(), found.message.c_str());
  for (size_t g = 0; g < found.groups.size(); ++g) {
    const VanishingPointGroup& group = found.groups[g];
    const Eigen::Vector3d& v = group.point_h;
    std::printf("  %5zu  %8zu  %6.0f  %6.2f  ", g, group.segments.size(), group.weight,
                group.rms_distance_px);
    if (std::abs(v.z()) > 1e-12) {
      std::printf("(%.1f, %.1f)%s\n", v.x() / v.z(), v.y() / v.z(),
                  static_cast<int>(g) < found.orthogonal_groups ? "  orthogonal" : "");
    } else {
      std::printf("at infinity towards (%.3f, %.3f)\n", v.x(), v.y());
    }
  }
}

int RunLines(const LinesArgs& args) {
  const Image image = ReadImage(args.path);
  std::vector<LineSegment> segments = DetectLineSegments(image);
  const VanishingPoints found = Group(args, image, &segments);
  if (args.json) {
    std::printf("%s\n", LinesJson(args, image, segments, found).dump(2).c_str());
  } else {
    PrintTable(segments, found);
  }
  std::fprintf(stderr, "%s: %s\n", args.path.c_str(), found.message.c_str());
  return found.groups.empty() ? kExitUnusable : kExitOk;
}

}  // namespace

void RegisterLines(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<LinesArgs>();
  CLI::App* command = app.add_subcommand(
      "lines", "a photo's line segments grouped by vanishing point, and f from them");
  command->add_option("photo", args->path, "the image (PNG, JPEG)")->required();
  command->add_option("--focal", args->focal, "a known focal length, pixels (held, not estimated)")
      ->check(CLI::PositiveNumber);
  AddDistortionOption(command, &args->distortion, "the segments' end points are undistorted");
  command->add_flag("--json", args->json, "print one JSON object on stdout");
  command->callback(
      [args, exit_code] { *exit_code = RunGuarded([&] { return RunLines(*args); }); });
}

}  // namespace viewaware::cli
