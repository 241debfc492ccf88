#include "cli/report.h"

#include <algorithm>
#include <cstdio>

#include "text_format.h"
#include "viewaware/demo.h"

namespace viewaware::cli {

namespace {

using json = nlohmann::ordered_json;

json PointJson(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

json SegmentJson(const Segment2d& s) { return json::array({PointJson(s.from), PointJson(s.to)}); }


std::string HexColor(const Eigen::Vector3d& rgb) {
  return Format("#%02x%02x%02x", static_cast<int>(rgb.x() + 0.5), static_cast<int>(rgb.y() + 0.5),
                static_cast<int>(rgb.z() + 0.5));
}

}  // namespace

json ObjectReportJson(const ImageObject& object, const std::vector<std::string>& warnings) {
  json report = json::object();
  report["file"] = object.source_path;
  report["category"] = object.category;
  report["image"] = {{"width", object.image.width}, {"height", object.image.height}};
  json frame = {{"origin", PointJson(object.frame.origin)}, {"up", PointJson(object.frame.up)}};
  const char* const axis_names[] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    frame["axis_" + std::string(axis_names[axis])] = SegmentJson(object.frame.axes[axis]);
  }
  json parallel = json::object();
  for (int axis = 0; axis < 3; ++axis) {
    json lines = json::array();
    for (const Segment2d& s : object.frame.parallel[axis]) lines.push_back(SegmentJson(s));
    parallel[axis_names[axis]] = lines;
  }
  frame["parallel"] = parallel;
  json circles = json::object();
  for (int axis = 0; axis < 3; ++axis) {
    json arcs = json::array();
    for (const std::vector<Eigen::Vector2d>& arc : object.frame.circles[axis]) {
      json points = json::array();
      for (const Eigen::Vector2d& p : arc) points.push_back(PointJson(p));
      arcs.push_back(points);
    }
    circles[axis_names[axis]] = arcs;
  }
  frame["circles"] = circles;
  report["frame"] = frame;
  json components = json::array();
  for (const Component& c : object.components) {
    components.push_back({{"name", c.name()},
                          {"type", c.type},
                          {"instance", c.instance},
                          {"shape_index", c.shape_index},
                          {"polygon_points", c.silhouette.size()},
                          {"pixels", c.pixel_count},
                          {"visible_pixels", c.visible_pixel_count},
                          {"major_color", HexColor(c.major_color_rgb)},
                          {"major_color_share", c.major_color_share}});
  }
  report["components"] = components;
  json edges = json::array();
  for (const ContactEdge& e : object.edges) {
    json points = json::array();
    for (const Eigen::Vector2d& p : e.contact_points) points.push_back(PointJson(p));
    edges.push_back({{"a", object.components[e.a].name()},
                     {"b", object.components[e.b].name()},
                     {"overlap_pixels", e.overlap_pixels},
                     {"contact_points", points}});
  }
  report["edges"] = edges;
  report["warnings"] = warnings;
  return report;
}

std::string ObjectReportText(const ImageObject& object, const std::vector<std::string>& warnings) {
  std::string text = Format("%s: category %s, image %dx%d\n", object.source_path.c_str(),
                            object.category.c_str(), object.image.width, object.image.height);
  const CoordinateFrame& f = object.frame;
  text += Format("frame: origin (%.1f, %.1f), up (%.1f, %.1f); parallel lines x %zu, y %zu, z %zu",
                 f.origin.x(), f.origin.y(), f.up.x(), f.up.y(), f.parallel[0].size(),
                 f.parallel[1].size(), f.parallel[2].size());
  text += Format("; circle arcs x %zu, y %zu, z %zu\n", f.circles[0].size(), f.circles[1].size(),
                 f.circles[2].size());
  text += Format("components (%zu):\n", object.components.size());
  text += Format("  %-3s %-16s %8s %8s %8s  %s\n", "#", "name", "pixels", "visible", "color",
                 "touches");
  for (size_t i = 0; i < object.components.size(); ++i) {
    const Component& c = object.components[i];
    std::string touches;
    for (int j : object.Neighbours(static_cast<int>(i))) {
      touches += (touches.empty() ? "" : ", ") + object.components[j].name();
    }
    text += Format("  %-3zu %-16s %8d %8d %8s  %s\n", i, c.name().c_str(), c.pixel_count,
                   c.visible_pixel_count, HexColor(c.major_color_rgb).c_str(),
                   touches.empty() ? "-" : touches.c_str());
  }
  text += Format("edges (%zu):\n", object.edges.size());
  for (const ContactEdge& e : object.edges) {
    text += Format("  %-16s -- %-16s %3zu contact points, %5d px overlap\n",
                   object.components[e.a].name().c_str(), object.components[e.b].name().c_str(),
                   e.contact_points.size(), e.overlap_pixels);
  }
  text += Format("warnings (%zu)%s\n", warnings.size(), warnings.empty() ? "" : ":");
  for (const std::string& w : warnings) text += "  " + w + "\n";
  return text;
}

void AddToTally(const ImageObject& object, int warning_count, CategoryTally* tally) {
  ++tally->images;
  tally->components += static_cast<int>(object.components.size());
  tally->edges += static_cast<int>(object.edges.size());
  tally->warnings += warning_count;
  for (const Component& c : object.components) {
    if (std::find(tally->types_seen.begin(), tally->types_seen.end(), c.type) ==
        tally->types_seen.end()) {
      tally->types_seen.push_back(c.type);
    }
  }
}

std::string TallyTable(const std::vector<CategoryTally>& tallies) {
  std::string text = Format("%-10s %6s %6s %10s %9s %6s %6s %8s   %s\n", "category", "images",
                            "failed", "components", "per image", "types", "edges", "warnings",
                            "Table 2 images");
  for (const CategoryTally& t : tallies) {
    text += Format("%-10s %6d %6d %10d %9.2f %6zu %6d %8d   %d\n", t.category.c_str(), t.images,
                   t.failed, t.components, t.images ? double(t.components) / t.images : 0.0,
                   t.types_seen.size(), t.edges, t.warnings, Table2ImageCount(t.category));
  }
  return text;
}

json TallyJson(const std::vector<CategoryTally>& tallies) {
  json list = json::array();
  for (const CategoryTally& t : tallies) {
    list.push_back({{"category", t.category},
                    {"images", t.images},
                    {"failed", t.failed},
                    {"components", t.components},
                    {"components_per_image", t.images ? double(t.components) / t.images : 0.0},
                    {"types_seen", t.types_seen},
                    {"edges", t.edges},
                    {"warnings", t.warnings},
                    {"table2_images", Table2ImageCount(t.category)}});
  }
  return list;
}

}  // namespace viewaware::cli
