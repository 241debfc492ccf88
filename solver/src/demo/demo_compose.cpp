#include "demo/demo_compose.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "demo/demo_mesh.h"
#include "demo/demo_models.h"
#include "demo/demo_random.h"
#include "demo/demo_raster.h"
#include "viewaware/category.h"
#include "viewaware/file_io.h"
#include "viewaware/image.h"

namespace viewaware::internal {
namespace {

using Eigen::Vector3d;
using nlohmann::ordered_json;

constexpr std::uint64_t kSceneStream = 1;  // demo.cpp's scene stream: the same objects

// A swapped part comes from the next image whose viewing direction differs from the base's by
// at least this much (the first image showing the same instances when none does): the paper's
// subject is parts photographed from *other* viewpoints (Fig. 2), and a part seen from the
// base's own viewpoint tells nothing of view-awareness. The demo's cameras fall into two groups
// some 60 degrees apart; before generator version 5 the first image showing the instances was
// taken, and half of the swapped parts came from less than 10 degrees away.
constexpr double kMinSwapViewAngleDeg = 30.0;

struct Sample {
  std::string stem;
  DemoObject object;
  DemoTruth truth;  // camera and annotated parts
};

std::string Name(const std::string& type, int instance) {
  return type + "#" + std::to_string(instance);
}

// Annotated instances of `type` in an image.
std::set<int> Instances(const Sample& sample, const std::string& type) {
  std::set<int> instances;
  for (const DemoPartTruth& part : sample.truth.parts) {
    if (part.component == type) instances.insert(part.instance);
  }
  return instances;
}

bool Annotated(const Sample& sample, const DemoPart& part) {
  return Instances(sample, part.component).count(part.instance) > 0;
}

const DemoPart* FindPart(const DemoObject& object, const std::string& type, int instance) {
  for (const DemoPart& part : object.parts) {
    if (part.component == type && part.instance == instance) return &part;
  }
  return nullptr;
}

// The viewing direction of an image: from the object's origin towards its camera.
Vector3d ViewDirection(const Sample& sample) {
  return sample.truth.camera.camera_center_in_world().normalized();
}

double ViewAngleDeg(const Sample& a, const Sample& b) {
  const double c = std::clamp(ViewDirection(a).dot(ViewDirection(b)), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

// The type each type attaches to on the way to the base type, through the category's slots
// (breadth first from the base type): a lamp's base hangs on its pole, the pole on the shade.
std::map<std::string, std::string> AttachmentParents(const CategorySpec& spec) {
  std::map<std::string, std::string> parent;
  std::vector<std::string> queue = {spec.base_type};
  std::set<std::string> seen = {spec.base_type};
  for (size_t k = 0; k < queue.size(); ++k) {
    for (const SlotPairing& slot : spec.slots) {
      for (const auto& [from, to] : {std::pair(slot.host, slot.guest), std::pair(slot.guest, slot.host)}) {
        if (from != queue[k] || seen.count(to)) continue;
        seen.insert(to);
        parent[to] = from;
        queue.push_back(to);
      }
    }
  }
  return parent;
}

// `part`, its own size kept, moved into the place of `replaced`, which was attached to
// `parent` (its box in the base model) and that parent is now at `parent_now` (moved, when it
// was itself imported): in x and y its face towards the parent where the replaced part's was
// when the replaced part lies beside the parent in that axis, else centred on it; in z its face towards the
// parent where the replaced part's was (bottoms for a part above the parent's centre, tops
// for one below; centred when they overlap in height), both moved with the parent's face.
// Along a chain (lamp: shade, pole, base) every imported part thus stays on the part it is
// attached to; placing each in the place of the part it replaces alone left a shorter
// imported pole hanging from the shade and the imported base on the ground, a gap between.
DemoPart PlacedAt(const DemoPart& part, const Cuboid& replaced, const Cuboid& parent,
                  const Cuboid& parent_now) {
  const Cuboid own = part.Bounds();
  Vector3d shift = replaced.center - own.center + (parent_now.center - parent.center);
  // Beside the parent in x or y (a wing on a fuselage's side, a handle on a cup's, an arm on
  // a torso's, a propeller on a nose): the face towards the parent where the replaced part's
  // was, moved with the parent's face. Centring a wider or narrower part left it off the side
  // or inside it (a jet's wings on a propeller plane stood 0.11 off the fuselage).
  constexpr double kTouching = 1e-9;
  for (int axis = 0; axis < 2; ++axis) {
    if (replaced.min_corner()[axis] >= parent.max_corner()[axis] - kTouching) {
      shift[axis] = replaced.min_corner()[axis] + (parent_now.max_corner()[axis] - parent.max_corner()[axis]) -
                    own.min_corner()[axis];
    } else if (replaced.max_corner()[axis] <= parent.min_corner()[axis] + kTouching) {
      shift[axis] = replaced.max_corner()[axis] + (parent_now.min_corner()[axis] - parent.min_corner()[axis]) -
                    own.max_corner()[axis];
    }
  }
  if (replaced.min_corner().z() >= parent.center.z()) {
    shift.z() = replaced.min_corner().z() + (parent_now.max_corner().z() - parent.max_corner().z()) -
                own.min_corner().z();
  } else if (replaced.max_corner().z() <= parent.center.z()) {
    shift.z() = replaced.max_corner().z() + (parent_now.min_corner().z() - parent.min_corner().z()) -
                own.max_corner().z();
  }
  DemoPart placed = part;
  for (DemoPrimitive& primitive : placed.primitives) {
    for (Vector3d& p : primitive.positions) p += shift;
    primitive.box.center += shift;
    for (DemoCircle& circle : primitive.circles) circle.center += shift;
  }
  return placed;
}

struct Swap {
  std::string type;
  int source = -1;  // index into the samples
  double view_angle_deg = 0.0;  // between the base's and the source's viewing directions
};

}  // namespace

int WriteDemoComposeCases(const DemoOptions& options, const std::string& category,
                          const std::string& folder, const std::vector<DemoFileSummary>& written) {
  std::vector<Sample> samples;
  for (size_t k = 0; k < written.size(); ++k) {
    if (written[k].category != category) continue;
    Sample sample;
    sample.stem = written[k].stem;
    const int index = static_cast<int>(samples.size()) + 1;  // images are numbered from 1
    DemoRandom random(DemoImageSeed(options.seed, category, index, kSceneStream));
    sample.object = BuildDemoObject(category, StrataOfImage(options.seed, category, index), &random);
    sample.truth = ReadDemoTruth(folder + "/" + sample.stem + ".truth.json");
    samples.push_back(std::move(sample));
  }
  const int n = static_cast<int>(samples.size());
  if (n < 2) return 0;
  const CategorySpec spec = LoadCategorySpec(category);
  std::vector<std::string> types;  // swappable: every type but the base
  for (const ComponentType& type : spec.types) {
    if (type.name != spec.base_type) types.push_back(type.name);
  }
  const std::map<std::string, std::string> parents = AttachmentParents(spec);
  int cases = 0;
  // Bases in image order; one with nothing to swap (a family without the other types) is
  // passed over, so that every category gets its cases. Case c (0-based) is case_<c + 1>.
  for (int base = 0; base < n && cases < kDemoComposeCases && !types.empty(); ++base) {
    const int c = cases;
    std::vector<Swap> swaps;
    // Every type the base shows but its base type (as Fig. 2 composes six components from four
    // images), each from the next image showing the same instances from another viewpoint
    // (kMinSwapViewAngleDeg); the search for each type starts one image further on.
    for (size_t t = 0; t < types.size(); ++t) {
      const std::string& type = types[(c + t) % types.size()];
      const std::set<int> wanted = Instances(samples[base], type);
      if (wanted.empty()) continue;
      int chosen = -1;
      for (int step = 1; step < n; ++step) {
        const int source = (base + step + static_cast<int>(swaps.size())) % n;
        if (source == base || Instances(samples[source], type) != wanted) continue;
        bool all_there = true;
        for (int instance : wanted) all_there &= FindPart(samples[source].object, type, instance) != nullptr;
        if (!all_there) continue;
        if (chosen < 0) chosen = source;
        if (ViewAngleDeg(samples[base], samples[source]) >= kMinSwapViewAngleDeg) {
          chosen = source;
          break;
        }
      }
      if (chosen >= 0) swaps.push_back({type, chosen, ViewAngleDeg(samples[base], samples[chosen])});
    }
    if (swaps.empty()) continue;

    // The true composite: the base's annotated parts, the swapped ones fitted into place,
    // parents before children (AttachmentParents), each on its parent as placed.
    const Sample& b = samples[base];
    DemoObject truth_object;
    truth_object.category = category;
    auto swap_of = [&](const std::string& type) -> const Swap* {
      for (const Swap& s : swaps) {
        if (s.type == type) return &s;
      }
      return nullptr;
    };
    auto depth_of = [&](std::string type) {
      int depth = 0;
      for (auto it = parents.find(type); it != parents.end(); it = parents.find(it->second)) ++depth;
      return depth;
    };
    std::vector<const DemoPart*> order;
    Cuboid anchor;
    for (const DemoPart& part : b.object.parts) {
      if (Annotated(b, part)) order.push_back(&part);
      if (part.component == spec.base_type) anchor = part.Bounds();
    }
    std::stable_sort(order.begin(), order.end(), [&](const DemoPart* x, const DemoPart* y) {
      return depth_of(x->component) < depth_of(y->component);
    });
    // Every part placed so far: its box in the base model and as placed. A child's parent is
    // the nearest placed part of its parent type (left as it is when there is none).
    std::vector<std::pair<const DemoPart*, Cuboid>> placed_boxes;
    auto parent_boxes = [&](const DemoPart& child, Cuboid* before, Cuboid* now) {
      const auto it = parents.find(child.component);
      if (it == parents.end()) return;
      double best_distance = std::numeric_limits<double>::infinity();
      for (const auto& [original, box] : placed_boxes) {
        if (original->component != it->second) continue;
        const double d = (original->Bounds().center - child.Bounds().center).norm();
        if (d < best_distance) {
          best_distance = d;
          *before = original->Bounds();
          *now = box;
        }
      }
    };
    for (const DemoPart* part : order) {
      const Swap* swap = swap_of(part->component);
      if (swap == nullptr) {
        truth_object.parts.push_back(*part);
      } else {
        const DemoPart* incoming = FindPart(samples[swap->source].object, part->component, part->instance);
        Cuboid parent = anchor, parent_now = anchor;  // no parent placed: the base part
        parent_boxes(*part, &parent, &parent_now);
        truth_object.parts.push_back(PlacedAt(*incoming, part->Bounds(), parent, parent_now));
      }
      placed_boxes.emplace_back(part, truth_object.parts.back().Bounds());
    }
    const DemoRender render = RenderDemoObject(b.truth.camera, truth_object, DemoLighting());
    const int width = render.color.width, height = render.color.height;
    Image rgba(width, height, 4), labels(width, height, 1);
    ordered_json levels = ordered_json::object();
    std::vector<int> level_of_part(truth_object.parts.size());
    for (size_t p = 0; p < truth_object.parts.size(); ++p) {
      level_of_part[p] = static_cast<int>(std::lround(255.0 * (p + 1) / truth_object.parts.size()));
      levels[Name(truth_object.parts[p].component, truth_object.parts[p].instance)] = level_of_part[p];
    }
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const int part = render.PartAt(x, y);
        if (part < 0) continue;
        std::uint8_t* out = rgba.at(x, y);
        const std::uint8_t* in = render.color.at(x, y);
        out[0] = in[0];
        out[1] = in[1];
        out[2] = in[2];
        out[3] = 255;
        *labels.at(x, y) = static_cast<std::uint8_t>(level_of_part[part]);
      }
    }
    char name[32];
    std::snprintf(name, sizeof(name), "case_%02d", c + 1);
    const std::string stem = folder + "/composites/" + name;
    ordered_json spec_json;
    spec_json["category"] = category;
    spec_json["base"] = "../" + b.stem + ".json";
    ordered_json parts = ordered_json::array();
    ordered_json angles = ordered_json::object();
    for (const Swap& swap : swaps) {
      parts.push_back({{"component", swap.type}, {"from", "../" + samples[swap.source].stem + ".json"}});
      angles[swap.type] = std::round(swap.view_angle_deg * 10.0) / 10.0;
    }
    spec_json["parts"] = parts;
    spec_json["truth"] = {{"image", std::string(name) + ".truth.png"},
                          {"labels_image", std::string(name) + ".truth.labels.png"},
                          {"labels", levels},
                          {"attachment", "each imported part, its own size kept, in the place of the part it replaces, on the part it attaches to"},
                          {"view_angle_deg", angles}};
    WritePng(stem + ".truth.png", rgba);
    WritePng(stem + ".truth.labels.png", labels);
    WriteFileAtomically(stem + ".spec.json", spec_json.dump(2) + "\n");
    ++cases;
  }
  return cases;
}

}  // namespace viewaware::internal
