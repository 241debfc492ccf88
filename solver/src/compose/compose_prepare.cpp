// Sources (calibrate + fit, cached), the assembly of components and their slots (§3.3).
#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include "compose/compose_cache.h"
#include "compose/compose_internal.h"
#include "viewaware/compose.h"
#include "viewaware/errors.h"

namespace viewaware {
namespace {

std::string Normalised(std::string name) {
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

bool IsSlotPair(const CategorySpec& spec, const std::string& a, const std::string& b) {
  for (const SlotPairing& slot : spec.slots) {
    if ((slot.host == a && slot.guest == b) || (slot.host == b && slot.guest == a)) return true;
  }
  return false;
}

std::string TypeOf(const std::string& component) {
  return component.substr(0, component.find('#'));
}

std::string ComponentList(const ImageObject& object) {
  std::string list;
  for (const Component& c : object.components) list += (list.empty() ? "" : ", ") + c.name();
  return list;
}

// The slots of component `index` of `object`: one per contact edge whose partner's type is
// paired with its own by the category's slots.
std::vector<Slot> SlotsOf(const CategorySpec& spec, const ImageObject& object, int index) {
  std::vector<Slot> slots;
  const Component& host = object.components[index];
  for (const ContactEdge& edge : object.edges) {
    if (edge.a != index && edge.b != index) continue;
    const Component& partner = object.components[edge.a == index ? edge.b : edge.a];
    if (!IsSlotPair(spec, host.type, partner.type)) continue;
    Slot slot;
    slot.partner_type = partner.type;
    slot.partner_name = partner.name();
    slot.contact_region = ContactRegion(*host.proxy, *partner.proxy);
    slot.contact_point = slot.contact_region.center;
    slot.partner_size = partner.proxy->size;
    slot.contact_points_px = edge.contact_points;
    slots.push_back(std::move(slot));
  }
  return slots;
}

// The slot of `host` that meets `guest`: the one recorded for the guest's name, else the one
// towards its type whose 3D contact point is nearest the guest's proxy. -1 when none.
int MatchingSlot(const ComposedComponent& host, const ComposedComponent& guest) {
  int best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < host.slots.size(); ++k) {
    const Slot& slot = host.slots[k];
    if (slot.partner_type != guest.type) continue;
    if (slot.partner_name == guest.name) return static_cast<int>(k);
    const double d = (slot.contact_point - guest.proxy.center).norm();
    if (d < best_distance) {
      best_distance = d;
      best = static_cast<int>(k);
    }
  }
  return best;
}

// Throws ComposeCancelled when `cancel` is set (read before and after each step of a source).
void ThrowIfCancelled(const CancelFlagObserver& cancel, const std::string& spec_path,
                      const std::string& path) {
  if (cancel.Cancelled()) throw ComposeCancelled(spec_path + ": cancelled while preparing " + path);
}

}  // namespace

std::shared_ptr<const ComposeSource> SourceCache::Get(const std::string& path,
                                                      const CategorySpec& spec,
                                                      const ComposeOptions& options,
                                                      const std::string& spec_path,
                                                      const std::string& field) {
  const std::string key = std::filesystem::path(path).lexically_normal().string();
  const auto found = sources_.find(key);
  if (found != sources_.end()) return found->second;
  CancelFlagObserver cancel(options.cancel);
  ThrowIfCancelled(cancel, spec_path, path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(spec_path, field, "no such file: " + path);
  }
  auto source = std::make_shared<ComposeSource>();
  source->path = path;
  const bool use_disk = !options.cache_dir.empty();
  std::string disk_key;
  try {
    std::string category = spec.name;
    try {
      category = ResolveCategory(path, "").name;
    } catch (const InputError&) {
      // No category.json beside the source: take it to be of the spec's category.
    }
    if (Normalised(category) != Normalised(spec.name)) {
      throw InputError(spec_path, field,
                       path + " is a " + category + ", not a " + spec.name);
    }
    if (use_disk) {
      // The masks and the contact graph are rebuilt from the annotation (cheap); what the
      // entry restores is the costly part: camera, proxies, major colours, inpainting.
      const internal::AnnotationBytes bytes = internal::ReadAnnotationBytes(path);
      disk_key = internal::FitCacheKey(bytes, spec, options);
      ImageObject object = internal::CachedFitObject(bytes, spec, options.scene);
      if (const auto cached = internal::ReadFitCache(options.cache_dir, disk_key, object)) {
        internal::RestoreFit(*cached, true, options.scene, &object);
        source->object = std::move(object);
        source->calibration.camera = cached->camera;
        source->from_disk_cache = true;
        ++disk_hits_;
        // An entry without textures (from `train`): with them, from now on.
        if (cached->textures.empty() &&
            internal::WriteFitCache(options.cache_dir, disk_key, *source)) {
          ++disk_writes_;
        }
        internal::CutBackgroundHoles(options.scene, &source->object);
        sources_[key] = source;
        return source;
      }
    }
    // Compositing is the consumer of the inpainted textures (§3.1): build them here.
    SceneOptions scene = options.scene;
    scene.build_textures = true;
    source->object = LoadImageObject(path, spec, scene, nullptr);
  } catch (const InputError& e) {
    if (e.file() == spec_path) throw;
    throw InputError(spec_path, field, e.what());
  }
  CalibrationOptions calibration = options.calibration;
  calibration.source = path;
  calibration.observers = cancel.With(options.calibration.observers);
  if (options.cancel != nullptr) {  // also the calibration's unobserved starts and rounds
    const std::function<bool()> own = calibration.stop_requested, flag = cancel.StopRequested();
    calibration.stop_requested = [own, flag] { return flag() || (own && own()); };
  }
  ThrowIfCancelled(cancel, spec_path, path);
  const bool calibrated =
      Calibrate(calibration, CalibrationInputOf(source->object), &source->calibration);
  ThrowIfCancelled(cancel, spec_path, path);
  if (!calibrated) {
    throw InputError(spec_path, field,
                     path + ": calibration failed: " + source->calibration.solve.message);
  }
  source->object.camera = source->calibration.camera;
  ProxyFitOptions fit = options.fit;
  fit.spec = &spec;
  fit.source = path;
  fit.observers = cancel.With(options.fit.observers);
  FitProxies(fit, source->calibration.camera, &source->object, &source->fit);
  ThrowIfCancelled(cancel, spec_path, path);
  for (const Component& component : source->object.components) {
    if (!component.proxy) {
      throw InputError(spec_path, field,
                       path + ": cuboid fit failed: " +
                           (source->fit.message.empty() ? source->fit.solve.message
                                                        : source->fit.message));
    }
  }
  if (use_disk && internal::WriteFitCache(options.cache_dir, disk_key, *source)) ++disk_writes_;
  internal::CutBackgroundHoles(options.scene, &source->object);
  sources_[key] = source;
  return source;
}

// Two proxies closer than this fraction of the smaller's size across the gap touch.
constexpr double kTouchingGapFraction = 0.1;

Cuboid ContactRegion(const Cuboid& a, const Cuboid& b) {
  const Eigen::Vector3d lo = a.min_corner().cwiseMax(b.min_corner());
  const Eigen::Vector3d hi = a.max_corner().cwiseMin(b.max_corner());
  if ((hi.array() >= lo.array()).all()) return {0.5 * (lo + hi), hi - lo};
  // Touching across a small gap in one axis (what a soft Side or On term leaves: robot_13's
  // arm stands 0.0005 off its torso, 1.5 % of its width): the overlap of the facing faces, on
  // the plane midway across the gap, as if they touched. The paper's rule alone switches
  // there from the intersection's centre to the whole face's, a jump of half the part's
  // overhang: the base's arm (touching) gave the upper half of its face, the imported one (off
  // by 0.0005) its whole face, and the imported arm stood 0.06 (18 px) too high.
  int gaps = 0, gap_axis = 0;
  for (int axis = 0; axis < 3; ++axis) {
    if (hi[axis] < lo[axis]) ++gaps, gap_axis = axis;
  }
  if (gaps == 1 && lo[gap_axis] - hi[gap_axis] <=
                       kTouchingGapFraction * std::min(a.size[gap_axis], b.size[gap_axis])) {
    Eigen::Vector3d size = hi - lo;
    size[gap_axis] = 0.0;
    return {0.5 * (lo + hi), size};
  }
  const bool a_smaller = a.size.prod() <= b.size.prod();
  const Cuboid& small = a_smaller ? a : b;
  const Cuboid& big = a_smaller ? b : a;
  Cuboid best = small;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      Cuboid face = small;
      face.center[axis] += 0.5 * sign * small.size[axis];
      face.size[axis] = 0.0;
      const Eigen::Vector3d nearest =
          face.center.cwiseMax(big.min_corner()).cwiseMin(big.max_corner());
      const double d = (face.center - nearest).norm();
      if (d < best_distance) {
        best_distance = d;
        best = face;
      }
    }
  }
  return best;
}

Eigen::Vector3d ContactPoint(const Cuboid& a, const Cuboid& b) {
  return ContactRegion(a, b).center;
}

Composition PrepareComposition(const ComposeSpec& spec, const ComposeOptions& options,
                               SourceCache* cache) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(spec.path, "options", why);
  Composition composition;
  composition.spec_path = spec.path;
  try {
    // A spec file's path is relative to the compose spec, as every path in it.
    std::string name = spec.category;
    const bool is_file = name.size() > 5 && name.compare(name.size() - 5, 5, ".json") == 0;
    if (is_file && std::filesystem::path(name).is_relative()) {
      name = (std::filesystem::path(spec.path).parent_path() / name).string();
    }
    composition.category = LoadCategorySpec(name);
  } catch (const InputError& e) {
    throw InputError(spec.path, "category", e.reason());
  }
  const CategorySpec& category = composition.category;
  composition.sources.push_back(cache->Get(spec.base_path, category, options, spec.path, "base"));
  const ComposeSource& base = *composition.sources[0];
  composition.base_camera = *base.object.camera;

  // Which base components stay; which source components come in.
  std::vector<bool> keep(base.object.components.size(), true);
  // "without": types the composite leaves out, every instance, the base's own included (a
  // synthesised component set lacking a type its base image has). Kept in spec.extra.
  if (spec.extra.contains("without")) {
    const nlohmann::ordered_json& without = spec.extra.at("without");
    if (!without.is_array()) throw InputError(spec.path, "without", "expected an array of component types");
    for (size_t k = 0; k < without.size(); ++k) {
      const std::string field = "without[" + std::to_string(k) + "]";
      if (!without[k].is_string() || category.FindType(without[k].get<std::string>()) == nullptr) {
        throw InputError(spec.path, field, without[k].dump() + " is not a component type of " + category.name);
      }
      for (size_t c = 0; c < keep.size(); ++c) {
        if (base.object.components[c].type == without[k].get<std::string>()) keep[c] = false;
      }
    }
  }
  struct Imported {
    int source, component, part;
  };
  std::vector<Imported> imported;
  for (size_t k = 0; k < spec.parts.size(); ++k) {
    const ComposePart& part = spec.parts[k];
    const std::string field = "parts[" + std::to_string(k) + "]";
    const std::string type = TypeOf(part.component);
    if (category.FindType(type) == nullptr) {
      throw InputError(spec.path, field + ".component",
                       "\"" + type + "\" is not a component type of " + category.name);
    }
    const bool whole_type = part.component.find('#') == std::string::npos;
    int source_index = -1;
    const auto source = cache->Get(part.from_path, category, options, spec.path, field + ".from");
    for (size_t s = 0; s < composition.sources.size(); ++s) {
      if (composition.sources[s] == source) source_index = static_cast<int>(s);
    }
    if (source_index < 0) {
      source_index = static_cast<int>(composition.sources.size());
      composition.sources.push_back(source);
    }
    int found = 0;
    for (size_t c = 0; c < source->object.components.size(); ++c) {
      const Component& component = source->object.components[c];
      if (component.type == type && (whole_type || component.name() == part.component)) {
        imported.push_back({source_index, static_cast<int>(c), static_cast<int>(k)});
        ++found;
      }
    }
    if (found == 0) {
      throw InputError(spec.path, field + ".component",
                       part.from + " has no component \"" + part.component +
                           "\" (it has: " + ComponentList(source->object) + ")");
    }
    for (size_t c = 0; c < base.object.components.size(); ++c) {
      const Component& component = base.object.components[c];
      if (component.type == type && (whole_type || component.name() == part.component)) {
        keep[c] = false;
      }
    }
  }

  auto add = [&](int source, int index) {
    const ImageObject& object = composition.sources[source]->object;
    const Component& component = object.components[index];
    ComposedComponent composed;
    composed.name = component.name();
    composed.type = component.type;
    composed.source = source;
    composed.component = index;
    composed.proxy = *component.proxy;  // identity into the base frame (compose.h)
    composed.shape = component.proxy_shape;
    composed.slots = SlotsOf(category, object, index);
    composition.components.push_back(std::move(composed));
  };
  for (size_t c = 0; c < keep.size(); ++c) {
    if (keep[c]) add(0, static_cast<int>(c));
  }
  const size_t first_imported = composition.components.size();
  for (const Imported& item : imported) add(item.source, item.component);
  // One component per name: a later part naming the same component wins.
  for (size_t i = 0; i < composition.components.size(); ++i) {
    for (size_t j = i + 1; j < composition.components.size(); ++j) {
      if (composition.components[i].name == composition.components[j].name) {
        composition.warnings.push_back(composition.components[j].name +
                                       " is imported twice; the later part is used");
        composition.components.erase(composition.components.begin() + i);
        --i;
        break;
      }
    }
  }

  // Slot pairs: two components whose types the category pairs, each with a slot towards
  // the other.
  std::vector<ComposedComponent>& parts = composition.components;
  for (size_t a = 0; a < parts.size(); ++a) {
    for (size_t b = a + 1; b < parts.size(); ++b) {
      if (!IsSlotPair(category, parts[a].type, parts[b].type)) continue;
      const int slot_a = MatchingSlot(parts[a], parts[b]);
      const int slot_b = MatchingSlot(parts[b], parts[a]);
      if (slot_a < 0 || slot_b < 0) continue;
      composition.pairs.push_back({static_cast<int>(a), static_cast<int>(b), slot_a, slot_b});
    }
  }
  if (parts.size() > 1) {
    for (size_t i = 0; i < parts.size(); ++i) {
      const bool paired = std::any_of(composition.pairs.begin(), composition.pairs.end(),
                                      [&](const SlotPair& p) {
                                        return p.a == static_cast<int>(i) ||
                                               p.b == static_cast<int>(i);
                                      });
      if (paired) continue;
      if (i < first_imported && parts[i].source == 0) {
        composition.warnings.push_back(parts[i].name + " (base) has no slot pair; kept in place");
        continue;
      }
      int part_index = 0;
      for (const Imported& item : imported) {
        if (item.source == parts[i].source && item.component == parts[i].component) {
          part_index = item.part;
        }
      }
      throw InputError(spec.path, "parts[" + std::to_string(part_index) + "].component",
                       parts[i].name + " from " + spec.parts[part_index].from +
                           " has no slot to connect to in the composite");
    }
  }
  internal::AssignConjoinBlocks(&composition);
  return composition;
}

}  // namespace viewaware
