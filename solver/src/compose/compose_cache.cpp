// The on-disk fit cache of the compose stage: keys, entries, reading and writing
// (compose_cache.h says what an entry holds and why it is never stale).
#include "compose/compose_cache.h"

#include <link.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "viewaware/errors.h"
#include "viewaware/file_io.h"

namespace viewaware {
namespace internal {
namespace {

constexpr const char* kFitFormat = "viewaware-compose-fit/4";
constexpr const char* kThemeFormat = "viewaware-compose-theme/1";

// Two FNV-1a 64 lanes with different offsets: a 128-bit key. Each value is added with its
// size so that ("ab", "c") and ("a", "bc") differ.
class Hasher {
 public:
  void Bytes(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
      a_ = (a_ ^ p[i]) * kPrime;
      b_ = (b_ ^ p[i]) * kPrime;
    }
    b_ ^= b_ >> 29;
  }
  void Add(const std::string& s) {
    Add(static_cast<std::uint64_t>(s.size()));
    Bytes(s.data(), s.size());
  }
  void Add(std::uint64_t v) { Bytes(&v, sizeof v); }
  void Add(int v) { Add(static_cast<std::uint64_t>(static_cast<std::int64_t>(v))); }
  void Add(bool v) { Add(static_cast<std::uint64_t>(v)); }
  void Add(double v) { Bytes(&v, sizeof v); }
  template <size_t N>
  void Add(const std::array<double, N>& values) {
    for (double v : values) Add(v);
  }
  std::string Hex() const {
    char out[33];
    std::snprintf(out, sizeof out, "%016llx%016llx", static_cast<unsigned long long>(a_),
                  static_cast<unsigned long long>(b_));
    return out;
  }

 private:
  static constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t a_ = 14695981039346656037ull;
  std::uint64_t b_ = 0x6c62272e07bb0142ull;
};

// The GNU build ids of every loaded ELF object (the program, the solver if shared, OpenCV,
// Ceres, ...), hashed: a rebuild of any of them changes it. Computed once per process.
int AddBuildId(dl_phdr_info* info, size_t, void* data) {
  auto* hasher = static_cast<Hasher*>(data);
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& header = info->dlpi_phdr[i];
    if (header.p_type != PT_NOTE) continue;
    const char* note = reinterpret_cast<const char*>(info->dlpi_addr + header.p_vaddr);
    const char* end = note + header.p_memsz;
    while (note + sizeof(ElfW(Nhdr)) <= end) {
      const auto* nhdr = reinterpret_cast<const ElfW(Nhdr)*>(note);
      const char* name = note + sizeof(ElfW(Nhdr));
      const char* desc = name + ((nhdr->n_namesz + 3) & ~3u);
      if (nhdr->n_type == NT_GNU_BUILD_ID && nhdr->n_namesz == 4 &&
          std::memcmp(name, "GNU", 4) == 0) {
        hasher->Bytes(desc, nhdr->n_descsz);
      }
      note = desc + ((nhdr->n_descsz + 3) & ~3u);
    }
  }
  return 0;
}

const std::string& BuildId() {
  static const std::string id = [] {
    Hasher hasher;
    hasher.Add(std::string(__DATE__ " " __TIME__));  // a fallback without build ids
    dl_iterate_phdr(AddBuildId, &hasher);
    return hasher.Hex();
  }();
  return id;
}

void AddScene(Hasher* h, const SceneOptions& o) {
  h->Add(o.contact_tolerance_px);
  h->Add(o.contact_samples);
  h->Add(o.inpaint_occluded);
  h->Add(o.inpaint_radius_px);
  h->Add(o.kmeans_attempts);
  h->Add(o.color_samples);
  h->Add(o.min_polygon_pixels);
}

void AddCalibration(Hasher* h, const CalibrationOptions& o) {
  for (double v : {o.focal_prior, o.focal_prior_weight, o.focal_prior_sigma, o.axis_weight,
                   o.line_weight, o.circle_weight, o.min_circle_width_px, o.extra_line_weight,
                   o.min_segment_length_px, o.min_axis_angle_deg, o.up_off_axis_warning,
                   o.max_focal_relative_sigma, o.silhouette_min_edge_px,
                   o.silhouette_max_fit_px, o.silhouette_min_coverage, o.silhouette_box_like}) {
    h->Add(v);
  }
  for (int v : {o.noise_rounds, o.max_iterations, o.max_starts, o.distortion_rounds,
                o.silhouette_rounds}) {
    h->Add(v);
  }
  h->Add(o.hold_focal);
  h->Add(o.use_silhouettes);
  h->Add(o.extra_lines_all_axes);
  h->Add(o.distortion);
  for (const auto& lines : o.extra_lines) {
    h->Add(static_cast<int>(lines.size()));
    for (const Segment2d& s : lines) {
      h->Add(std::array<double, 4>{s.from.x(), s.from.y(), s.to.x(), s.to.y()});
    }
  }
  h->Add(o.start_camera.has_value());
  if (o.start_camera) {
    const Camera& c = *o.start_camera;
    h->Add(std::array<double, 7>{c.focal, c.euler_zyx.x(), c.euler_zyx.y(), c.euler_zyx.z(),
                                 c.translation.x(), c.translation.y(), c.translation.z()});
    h->Add(c.distortion);
  }
}

void AddFit(Hasher* h, const ProxyFitOptions& o) {
  for (double v : {o.fit_weight, o.unary_weight, o.pair_weight, o.function_tolerance,
                   o.initial_trust_region_radius, o.init.vp_tolerance_deg,
                   o.init.thin_elongation, o.init.min_polygon_area_px}) {
    h->Add(v);
  }
  h->Add(static_cast<int>(o.fit_coordinates));
  for (bool v : {o.glob_reflection, o.on_ground, o.symmetry, o.symmetric_sizes, o.on, o.side}) h->Add(v);
  h->Add(o.max_iterations);
  h->Add(o.init.max_sides);
  h->Add(o.init.max_iterations);
  h->Add(o.initial != nullptr);
  if (o.initial) {
    for (const Cuboid& c : *o.initial) {
      h->Add(std::array<double, 6>{c.center.x(), c.center.y(), c.center.z(), c.size.x(),
                                   c.size.y(), c.size.z()});
    }
  }
}

Hasher KeyBase(const char* format, const AnnotationBytes& bytes, const CategorySpec& spec,
               const ComposeOptions& options) {
  Hasher h;
  h.Add(std::string(format));
  h.Add(BuildId());
  h.Add(bytes.annotation);
  h.Add(bytes.image);
  h.Add(CategorySpecToJson(spec));
  AddScene(&h, options.scene);
  return h;
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d Vec3(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error("expected 3 numbers");
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

std::string EntryPath(const std::string& dir, const std::string& key, const char* suffix) {
  return (std::filesystem::path(dir) / (key + suffix)).string();
}

// The entry's JSON when it exists, parses and is of `format` and `key`; else null.
nlohmann::json ReadEntry(const std::string& dir, const std::string& key, const char* suffix,
                         const char* format) {
  const std::string path = EntryPath(dir, key, suffix);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return nullptr;
  try {
    nlohmann::json root = nlohmann::json::parse(ReadFileToString(path));
    if (root.is_object() && root.value("format", "") == format && root.value("key", "") == key) {
      return root;
    }
  } catch (const std::exception&) {
    // Unreadable or corrupt: a miss.
  }
  return nullptr;
}

bool WriteEntry(const std::string& dir, const std::string& key, const char* suffix,
                const nlohmann::json& root) {
  try {
    WriteFileAtomically(EntryPath(dir, key, suffix), root.dump() + "\n");
    return true;
  } catch (const std::exception&) {
    return false;  // a read-only or full disk: run uncached
  }
}

// Calls f(i) for the pixels i (row-major index) of `component`'s mask, in row-major order,
// scanning only the bounding box of its silhouette (the mask holds nothing outside it).
template <typename F>
void ForMaskPixels(const Component& component, F&& f) {
  const int width = component.mask.width, height = component.mask.height;
  double x0 = width, y0 = height, x1 = 0, y1 = 0;
  for (const Eigen::Vector2d& p : component.silhouette) {
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  }
  const int left = std::max(0, static_cast<int>(std::floor(x0)) - 1);
  const int top = std::max(0, static_cast<int>(std::floor(y0)) - 1);
  const int right = std::min(width, static_cast<int>(std::ceil(x1)) + 2);
  const int bottom = std::min(height, static_cast<int>(std::ceil(y1)) + 2);
  const std::vector<std::uint8_t>& mask = component.mask.pixels;
  for (int y = top; y < bottom; ++y) {
    for (size_t i = static_cast<size_t>(y) * width + left, end = i + (right - left); i < end; ++i) {
      if (mask[i] != 0) f(i);
    }
  }
}

}  // namespace

AnnotationBytes ReadAnnotationBytes(const std::string& path) {
  AnnotationBytes bytes;
  bytes.annotation = ReadFileToString(path);
  bytes.document = ParseLabelMe(bytes.annotation, path);
  if (bytes.document.image_data.empty()) {
    try {
      bytes.image = ReadFileToString(bytes.document.ResolvedImagePath());
    } catch (const InputError&) {
      // LoadLabelMeImage reports a missing image with its own message.
    }
  }
  return bytes;
}

std::string FitCacheKey(const AnnotationBytes& bytes, const CategorySpec& spec,
                        const ComposeOptions& options) {
  Hasher h = KeyBase(kFitFormat, bytes, spec, options);
  AddCalibration(&h, options.calibration);
  AddFit(&h, options.fit);
  return h.Hex();
}

std::string ThemeCacheKey(const AnnotationBytes& bytes, const CategorySpec& spec,
                          const ComposeOptions& options) {
  Hasher h = KeyBase(kThemeFormat, bytes, spec, options);
  const ColorOptions& c = options.color_options;
  h.Add(c.theme_size);
  h.Add(c.theme_samples);
  h.Add(c.kmeans_attempts);
  return h.Hex();
}

std::optional<CachedFit> ReadFitCache(const std::string& dir, const std::string& key,
                                      const ImageObject& object) {
  const nlohmann::json root = ReadEntry(dir, key, ".fit.json", kFitFormat);
  if (root.is_null()) return std::nullopt;
  try {
    CachedFit fit;
    const nlohmann::json& camera = root.at("camera");
    fit.camera.focal = camera.at("focal").get<double>();
    fit.camera.euler_zyx = Vec3(camera.at("euler_zyx"));
    fit.camera.translation = Vec3(camera.at("translation"));
    fit.camera.width = camera.at("width").get<int>();
    fit.camera.height = camera.at("height").get<int>();
    fit.camera.distortion = camera.at("distortion").get<std::array<double, 5>>();
    if (fit.camera.width != object.image.width || fit.camera.height != object.image.height) {
      return std::nullopt;
    }
    const nlohmann::json& components = root.at("components");
    if (!components.is_array() || components.size() != object.components.size()) {
      return std::nullopt;
    }
    for (size_t i = 0; i < components.size(); ++i) {
      const nlohmann::json& c = components[i];
      const Component& component = object.components[i];
      if (c.at("name").get<std::string>() != component.name()) return std::nullopt;
      Cuboid proxy;
      proxy.center = Vec3(c.at("proxy").at("center"));
      proxy.size = Vec3(c.at("proxy").at("size"));
      fit.proxies.push_back(proxy);
      ProxyShape shape = ProxyShape::kBox;
      if (!ProxyShapeFromString(c.at("proxy").at("shape").get<std::string>(), &shape)) return std::nullopt;
      fit.shapes.push_back(shape);
      fit.major_colors.push_back({Vec3(c.at("major_color_rgb")), Vec3(c.at("major_color_lab"))});
      fit.major_color_shares.push_back(c.at("major_color_share").get<double>());
      // Every component's texture, or none of them.
      if (c.contains("texture") != components[0].contains("texture")) return std::nullopt;
      if (!c.contains("texture")) continue;
      std::string texture = Base64Decode(c.at("texture").get<std::string>(), "fit cache");
      size_t pixels = 0;
      ForMaskPixels(component, [&](size_t) { ++pixels; });
      if (texture.size() != 3 * pixels) return std::nullopt;
      fit.textures.push_back(std::move(texture));
    }
    return fit;
  } catch (const std::exception&) {
    return std::nullopt;  // a field missing or mistyped: a miss
  }
}

bool WriteFitCache(const std::string& dir, const std::string& key, const ComposeSource& source) {
  const ImageObject& object = source.object;
  if (!object.camera) return false;
  const Camera& camera = *object.camera;
  nlohmann::json components = nlohmann::json::array();
  bool textures = true;
  for (const Component& component : object.components) textures = textures && !component.texture.empty();
  for (const Component& component : object.components) {
    if (!component.proxy) return false;
    nlohmann::json entry = {{"name", component.name()},
                            {"proxy", {{"center", Vec(component.proxy->center)},
                                       {"size", Vec(component.proxy->size)},
                                       {"shape", ToString(component.proxy_shape)}}},
                            {"major_color_rgb", Vec(component.major_color_rgb)},
                            {"major_color_lab", Vec(component.major_color_lab)},
                            {"major_color_share", component.major_color_share}};
    if (textures) {
      std::string texture;
      ForMaskPixels(component, [&](size_t i) {
        texture.append(reinterpret_cast<const char*>(&component.texture.pixels[3 * i]), 3);
      });
      entry["texture"] = Base64Encode(texture);
    }
    components.push_back(std::move(entry));
  }
  const nlohmann::json root = {
      {"format", kFitFormat},
      {"key", key},
      {"annotation", source.path},
      {"camera",
       {{"focal", camera.focal},
        {"euler_zyx", Vec(camera.euler_zyx)},
        {"translation", Vec(camera.translation)},
        {"width", camera.width},
        {"height", camera.height},
        {"distortion", camera.distortion}}},
      {"components", components}};
  return WriteEntry(dir, key, ".fit.json", root);
}

ImageObject CachedFitObject(const AnnotationBytes& bytes, const CategorySpec& spec,
                            const SceneOptions& scene) {
  SceneOptions cheap = scene;
  cheap.build_textures = false;
  cheap.color_samples = 2;
  cheap.kmeans_attempts = 1;
  return BuildImageObject(bytes.document, LoadLabelMeImage(bytes.document, cheap.NeedsPixels()), spec,
                          cheap, nullptr);
}

void RestoreFit(const CachedFit& fit, bool textures, const SceneOptions& scene, ImageObject* object) {
  object->camera = fit.camera;
  const Image& image = object->image;
  for (size_t k = 0; k < object->components.size(); ++k) {
    Component& component = object->components[k];
    component.proxy = fit.proxies[k];
    component.proxy_shape = fit.shapes[k];
    component.major_color_rgb = fit.major_colors[k][0];
    component.major_color_lab = fit.major_colors[k][1];
    component.major_color_share = fit.major_color_shares[k];
    if (!textures) continue;
    if (fit.textures.empty()) {
      component.texture = ComponentTexture(image, component, scene);
      continue;
    }
    // The texture: the cached pixels inside the mask, black outside (as ComponentTexture
    // builds it). Every mask pixel is cached: ComponentTexture inpaints the occluded pixels
    // and the visible ones along them, so which pixels are the image's own is its business.
    component.texture = Image(image.width, image.height, 3, 0);
    const char* texture = fit.textures[k].data();
    ForMaskPixels(component, [&](size_t i) {
      std::memcpy(&component.texture.pixels[3 * i], texture, 3);
      texture += 3;
    });
  }
}

std::optional<ColorSet> ReadThemeCache(const std::string& dir, const std::string& key) {
  const nlohmann::json root = ReadEntry(dir, key, ".theme.json", kThemeFormat);
  if (root.is_null()) return std::nullopt;
  try {
    ColorSet theme;
    for (const nlohmann::json& lab : root.at("lab")) theme.lab.push_back(Vec3(lab));
    theme.weights = root.at("weights").get<std::vector<double>>();
    if (theme.weights.size() != theme.lab.size()) return std::nullopt;
    return theme;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

bool WriteThemeCache(const std::string& dir, const std::string& key, const ColorSet& theme) {
  nlohmann::json lab = nlohmann::json::array();
  for (const Eigen::Vector3d& c : theme.lab) lab.push_back(Vec(c));
  return WriteEntry(dir, key, ".theme.json",
                    {{"format", kThemeFormat}, {"key", key}, {"lab", lab},
                     {"weights", theme.weights}});
}

}  // namespace internal

std::string DefaultComposeCacheDir() {
  if (const char* dir = std::getenv("VIEWAWARE_COMPOSE_CACHE"); dir && *dir) return dir;
  std::filesystem::path base;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    base = xdg;
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    base = std::filesystem::path(home) / ".cache";
  } else {
    return "";
  }
  return (base / "viewaware" / "compose").string();
}

}  // namespace viewaware
