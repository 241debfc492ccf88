#include "viewaware/viz/scene3d.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include <glm/gtc/type_ptr.hpp>

#include "gl.h"
#include "gl_camera.h"
#include "viewaware/viz/image_view.h"

namespace viewaware::viz {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Vertex {
  float position[3];
  float normal[3];
  float color[4];
  float uv[2];
};

struct Rgba {
  float r, g, b, a;
};

Rgba FromImColor(ImU32 color, float alpha_scale = 1.0f) {
  return {((color >> IM_COL32_R_SHIFT) & 0xFF) / 255.0f,
          ((color >> IM_COL32_G_SHIFT) & 0xFF) / 255.0f,
          ((color >> IM_COL32_B_SHIFT) & 0xFF) / 255.0f,
          ((color >> IM_COL32_A_SHIFT) & 0xFF) / 255.0f * alpha_scale};
}

Vertex MakeVertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Rgba& c,
                  float u = 0.0f, float v = 0.0f) {
  Vertex vertex;
  vertex.position[0] = static_cast<float>(p.x());
  vertex.position[1] = static_cast<float>(p.y());
  vertex.position[2] = static_cast<float>(p.z());
  vertex.normal[0] = static_cast<float>(n.x());
  vertex.normal[1] = static_cast<float>(n.y());
  vertex.normal[2] = static_cast<float>(n.z());
  vertex.color[0] = c.r;
  vertex.color[1] = c.g;
  vertex.color[2] = c.b;
  vertex.color[3] = c.a;
  vertex.uv[0] = u;
  vertex.uv[1] = v;
  return vertex;
}

void AddLine(std::vector<Vertex>* lines, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Rgba& color) {
  lines->push_back(MakeVertex(a, Eigen::Vector3d::UnitZ(), color));
  lines->push_back(MakeVertex(b, Eigen::Vector3d::UnitZ(), color));
}

void AddQuad(std::vector<Vertex>* triangles, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d, const Eigen::Vector3d& normal,
             const Rgba& color) {
  for (const Eigen::Vector3d* p : {&a, &b, &c, &a, &c, &d}) {
    triangles->push_back(MakeVertex(*p, normal, color));
  }
}

void AddBoxFaces(std::vector<Vertex>* triangles, const Cuboid& cuboid, const Rgba& color) {
  const auto corner = [&](int i) { return cuboid.Corner(i); };
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const int base = side << axis;
      const int bu = 1 << u, bv = 1 << v;
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      normal[axis] = side ? 1.0 : -1.0;
      AddQuad(triangles, corner(base), corner(base | bu), corner(base | bu | bv),
              corner(base | bv), normal, color);
    }
  }
}

void AddBoxEdges(std::vector<Vertex>* lines, const Cuboid& cuboid, const Rgba& color) {
  for (const auto& edge : Cuboid::Edges()) {
    AddLine(lines, cuboid.Corner(edge[0]), cuboid.Corner(edge[1]), color);
  }
}

Rgba Darker(const Rgba& c, float factor) { return {c.r * factor, c.g * factor, c.b * factor, c.a}; }

Rgba LinkColor(LinkKind kind) {
  switch (kind) {
    case LinkKind::kOn: return {1.0f, 0.6f, 0.1f, 1.0f};
    case LinkKind::kSide: return {0.2f, 0.85f, 0.95f, 1.0f};
    case LinkKind::kSymmetry: return {0.95f, 0.3f, 0.9f, 1.0f};
  }
  return {1, 1, 1, 1};
}

constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
layout(location = 3) in vec2 a_uv;
uniform mat4 u_clip_from_world;
out vec3 v_normal;
out vec4 v_color;
out vec2 v_uv;
void main() {
  gl_Position = u_clip_from_world * vec4(a_position, 1.0);
  v_normal = a_normal;
  v_color = a_color;
  v_uv = a_uv;
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in vec3 v_normal;
in vec4 v_color;
in vec2 v_uv;
uniform int u_mode;  // 0 flat, 1 lit, 2 textured
uniform vec3 u_light;
uniform sampler2D u_texture;
out vec4 frag_color;
void main() {
  if (u_mode == 2) {
    frag_color = texture(u_texture, v_uv) * v_color;
  } else if (u_mode == 1) {
    float diffuse = abs(dot(normalize(v_normal), u_light));
    frag_color = vec4(v_color.rgb * (0.35 + 0.65 * diffuse), v_color.a);
  } else {
    frag_color = v_color;
  }
}
)";

// The GL state Render changes and gives back: framebuffer, viewport, program, vertex array
// and 2D texture binding, restored when it goes out of scope.
class SavedGlState {
 public:
  SavedGlState() {
    glGetIntegerv(GL_FRAMEBUFFER_BINDING, &framebuffer_);
    glGetIntegerv(GL_VIEWPORT, viewport_);
    glGetIntegerv(GL_CURRENT_PROGRAM, &program_);
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vao_);
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &texture_);
  }
  ~SavedGlState() {
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(static_cast<GLuint>(program_));
    glBindVertexArray(static_cast<GLuint>(vao_));
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(texture_));
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(framebuffer_));
    glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
  }
  SavedGlState(const SavedGlState&) = delete;
  SavedGlState& operator=(const SavedGlState&) = delete;

 private:
  GLint framebuffer_ = 0, program_ = 0, vao_ = 0, texture_ = 0;
  GLint viewport_[4] = {0, 0, 0, 0};
};

// Binds the target, clears it and sets the depth, blend and polygon-offset state.
void BeginScene(const internal::FramebufferTarget& target, const Scene3dOptions& options) {
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glViewport(0, 0, target.width, target.height);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(options.clear_rgba[0], options.clear_rgba[1], options.clear_rgba[2],
               options.clear_rgba[3]);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 1.0f);  // lines drawn on faces win the depth test
}

// The opaque geometry of a frame, by how it is shaded, and the ghosts drawn after it.
struct OpaqueBatches {
  std::vector<Vertex> lines, lit, flat, billboard;
  std::vector<int> ghosts;  // indices into Scene3d::cuboids
};

// The ground grid, every fifth line brighter, then the world axes drawn over it.
void AddGroundGrid(const Scene3dOptions& options, std::vector<Vertex>* lines) {
  if (options.show_grid && options.grid_step > 0.0) {
    const int n = static_cast<int>(std::floor(options.grid_extent / options.grid_step + 1e-9));
    const double e = n * options.grid_step;
    for (int i = -n; i <= n; ++i) {
      const double s = i * options.grid_step;
      const Rgba c = (i % 5 == 0) ? Rgba{0.42f, 0.44f, 0.48f, 1.0f}
                                  : Rgba{0.27f, 0.28f, 0.31f, 1.0f};
      AddLine(lines, {s, -e, 0.0}, {s, e, 0.0}, c);
      AddLine(lines, {-e, s, 0.0}, {e, s, 0.0}, c);
    }
  }
  AddLine(lines, {0, 0, 0.001}, {0.3, 0, 0.001}, {0.9f, 0.2f, 0.2f, 1.0f});
  AddLine(lines, {0, 0, 0.001}, {0, 0.3, 0.001}, {0.2f, 0.8f, 0.25f, 1.0f});
  AddLine(lines, {0, 0, 0.001}, {0, 0, 0.3}, {0.25f, 0.45f, 1.0f, 1.0f});
}

// Proxies in their styles (ghosts are only listed), then the slots as small red boxes.
void AddCuboidsAndSlots(const Scene3d& scene, OpaqueBatches* batches) {
  for (size_t i = 0; i < scene.cuboids.size(); ++i) {
    const SceneCuboid& item = scene.cuboids[i];
    const Rgba color = FromImColor(item.color);
    switch (item.style) {
      case CuboidStyle::kSolid: AddBoxFaces(&batches->lit, item.cuboid, color); break;
      case CuboidStyle::kWireframe: AddBoxEdges(&batches->lines, item.cuboid, color); break;
      case CuboidStyle::kSolidWireframe:
        AddBoxFaces(&batches->lit, item.cuboid, color);
        AddBoxEdges(&batches->lines, item.cuboid, Darker(color, 0.45f));
        break;
      case CuboidStyle::kGhost: batches->ghosts.push_back(static_cast<int>(i)); break;
    }
  }
  for (const Cuboid& slot : scene.slots) {
    AddBoxFaces(&batches->lit, slot, {0.9f, 0.12f, 0.1f, 1.0f});
    AddBoxEdges(&batches->lines, slot, {0.4f, 0.05f, 0.05f, 1.0f});
  }
}

// Each contact point as a yellow disc of `radius` on the ground-parallel plane.
void AddContactDiscs(const std::vector<Eigen::Vector3d>& contacts, double radius,
                     std::vector<Vertex>* flat) {
  const int segments = 20;
  const Rgba c{1.0f, 0.9f, 0.15f, 1.0f};
  for (const Eigen::Vector3d& contact : contacts) {
    for (int k = 0; k < segments; ++k) {
      const double a0 = 2.0 * kPi * k / segments, a1 = 2.0 * kPi * (k + 1) / segments;
      const Eigen::Vector3d p0 =
          contact + radius * Eigen::Vector3d(std::cos(a0), std::sin(a0), 0.0);
      const Eigen::Vector3d p1 =
          contact + radius * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0.0);
      for (const Eigen::Vector3d* p : {&contact, &p0, &p1}) {
        flat->push_back(MakeVertex(*p, Eigen::Vector3d::UnitZ(), c));
      }
    }
  }
}

// The source camera's frustum: edges from its centre to the image corners, cut `depth`
// along the optical axis, and the image rectangle there. Returns the four corners (image
// corners (0, 0), (w, 0), (w, h), (0, h)) for the billboard.
std::array<Eigen::Vector3d, 4> AddSourceFrustum(const Camera& source, double depth,
                                                std::vector<Vertex>* lines) {
  const Eigen::Vector3d apex = source.camera_center_in_world();
  const Eigen::Vector3d axis = source.cam_from_world_rotation().transpose().col(2);
  const double w = source.width, h = source.height;
  const Eigen::Vector2d pixels[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  std::array<Eigen::Vector3d, 4> corners;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d ray = source.RayDirectionInWorld(pixels[k]);
    corners[k] = apex + ray * (depth / ray.dot(axis));
  }
  const Rgba c{0.95f, 0.95f, 0.6f, 1.0f};
  for (int k = 0; k < 4; ++k) {
    AddLine(lines, apex, corners[k], c);
    AddLine(lines, corners[k], corners[(k + 1) % 4], c);
  }
  return corners;
}

// Two textured triangles spanning the frustum's far rectangle, the image upright on it.
void AddBillboard(const std::array<Eigen::Vector3d, 4>& corners, const Eigen::Vector3d& normal,
                  std::vector<Vertex>* billboard) {
  const Rgba white{1.0f, 1.0f, 1.0f, 1.0f};
  const float uvs[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int k : {0, 1, 2, 0, 2, 3}) {
    billboard->push_back(MakeVertex(corners[k], normal, white, uvs[k][0], uvs[k][1]));
  }
}

// A translucent square of half size `extent` on the symmetry plane, standing on the ground
// (lying on it for kXY).
std::vector<Vertex> SymmetryPlaneQuad(Plane plane, double extent) {
  const double e = extent;
  std::vector<Vertex> quad;
  const Rgba c{0.95f, 0.3f, 0.9f, 0.18f};
  switch (plane) {
    case Plane::kYZ:
      AddQuad(&quad, {0, -e, 0}, {0, e, 0}, {0, e, 2 * e}, {0, -e, 2 * e}, {1, 0, 0}, c);
      break;
    case Plane::kXZ:
      AddQuad(&quad, {-e, 0, 0}, {e, 0, 0}, {e, 0, 2 * e}, {-e, 0, 2 * e}, {0, 1, 0}, c);
      break;
    case Plane::kXY:
      AddQuad(&quad, {-e, -e, 0}, {e, -e, 0}, {e, e, 0}, {-e, e, 0}, {0, 0, 1}, c);
      break;
  }
  return quad;
}

}  // namespace

const char* ToString(CuboidStyle style) {
  switch (style) {
    case CuboidStyle::kSolid: return "solid";
    case CuboidStyle::kWireframe: return "wireframe";
    case CuboidStyle::kSolidWireframe: return "solid_wireframe";
    case CuboidStyle::kGhost: return "ghost";
  }
  return "?";
}

bool CuboidStyleFromString(const std::string& name, CuboidStyle* style) {
  for (CuboidStyle s : {CuboidStyle::kSolid, CuboidStyle::kWireframe,
                        CuboidStyle::kSolidWireframe, CuboidStyle::kGhost}) {
    if (name == ToString(s)) {
      *style = s;
      return true;
    }
  }
  return false;
}

const char* ToString(LinkKind kind) {
  switch (kind) {
    case LinkKind::kOn: return "On";
    case LinkKind::kSide: return "Side";
    case LinkKind::kSymmetry: return "Symmetry";
  }
  return "?";
}

bool LinkKindFromString(const std::string& name, LinkKind* kind) {
  for (LinkKind k : {LinkKind::kOn, LinkKind::kSide, LinkKind::kSymmetry}) {
    if (name == ToString(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

struct Scene3dRenderer::Impl {
  GLuint program = 0;
  GLuint vao = 0;
  GLuint vbo = 0;
  GLint clip_from_world = -1, mode = -1, light = -1, texture_unit = -1;
  internal::FramebufferTarget target;
  ImageTexture billboard;
  const Image* billboard_source = nullptr;
  std::uint64_t billboard_id = 0;
  int billboard_width = 0, billboard_height = 0;

  void Draw(const std::vector<Vertex>& vertices, GLenum primitive, int shading) {
    if (vertices.empty()) return;
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                 vertices.data(), GL_STREAM_DRAW);
    glUniform1i(mode, shading);
    glDrawArrays(primitive, 0, static_cast<GLsizei>(vertices.size()));
  }

  void RenderView(const Scene3d& scene, const internal::GlView& view, bool show_source_camera,
                  const Scene3dOptions& options);
  void UseProgram(const internal::GlView& view, const Scene3dOptions& options);
  OpaqueBatches CollectOpaque(const Scene3d& scene, bool show_source_camera,
                              const Scene3dOptions& options);
  void UploadBillboard(const Image& image, std::uint64_t image_id);
  void DrawOpaque(const OpaqueBatches& batches);
  void DrawLinksOnTop(const std::vector<Scene3d::Link>& links);
  void DrawTranslucent(const Scene3d& scene, std::vector<int> ghosts,
                       const Eigen::Vector3d& eye, const Scene3dOptions& options);
};

Scene3dRenderer::Scene3dRenderer() : impl_(std::make_unique<Impl>()) {
  impl_->program = internal::BuildProgram(kVertexShader, kFragmentShader);
  impl_->clip_from_world = glGetUniformLocation(impl_->program, "u_clip_from_world");
  impl_->mode = glGetUniformLocation(impl_->program, "u_mode");
  impl_->light = glGetUniformLocation(impl_->program, "u_light");
  impl_->texture_unit = glGetUniformLocation(impl_->program, "u_texture");
  glGenVertexArrays(1, &impl_->vao);
  glGenBuffers(1, &impl_->vbo);
  glBindVertexArray(impl_->vao);
  glBindBuffer(GL_ARRAY_BUFFER, impl_->vbo);
  const auto attribute = [](GLuint index, GLint size, size_t offset) {
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offset));
  };
  attribute(0, 3, offsetof(Vertex, position));
  attribute(1, 3, offsetof(Vertex, normal));
  attribute(2, 4, offsetof(Vertex, color));
  attribute(3, 2, offsetof(Vertex, uv));
  glBindVertexArray(0);
}

Scene3dRenderer::~Scene3dRenderer() {
  impl_->target.Release();
  glDeleteBuffers(1, &impl_->vbo);
  glDeleteVertexArrays(1, &impl_->vao);
  glDeleteProgram(impl_->program);
}

// Opaque geometry, then the constraint links over it, then the translucent ghosts and
// symmetry plane, into the target resized to the view.
void Scene3dRenderer::Impl::RenderView(const Scene3d& scene, const internal::GlView& view,
                                       bool show_source_camera, const Scene3dOptions& options) {
  const SavedGlState saved;
  target.Resize(view.width, view.height);
  BeginScene(target, options);
  UseProgram(view, options);
  const OpaqueBatches batches = CollectOpaque(scene, show_source_camera, options);
  DrawOpaque(batches);
  DrawLinksOnTop(scene.links);
  DrawTranslucent(scene, batches.ghosts, view.eye_in_world, options);
}

void Scene3dRenderer::Impl::UseProgram(const internal::GlView& view,
                                       const Scene3dOptions& options) {
  glUseProgram(program);
  glUniformMatrix4fv(clip_from_world, 1, GL_FALSE, glm::value_ptr(view.clip_from_world));
  const glm::vec3 towards_light(glm::normalize(internal::ToGlm(options.light_direction)));
  glUniform3fv(light, 1, glm::value_ptr(towards_light));
  glUniform1i(texture_unit, 0);
  glBindVertexArray(vao);
}

OpaqueBatches Scene3dRenderer::Impl::CollectOpaque(const Scene3d& scene, bool show_source_camera,
                                                   const Scene3dOptions& options) {
  OpaqueBatches batches;
  AddGroundGrid(options, &batches.lines);
  AddCuboidsAndSlots(scene, &batches);
  AddContactDiscs(scene.contacts, options.contact_radius, &batches.flat);
  const std::optional<Camera>& source = scene.source_camera;
  if (show_source_camera && source && source->IsFinite() && source->width > 0) {
    const auto corners = AddSourceFrustum(*source, options.frustum_depth, &batches.lines);
    if (scene.source_image != nullptr && !scene.source_image->empty()) {
      UploadBillboard(*scene.source_image, scene.source_image_id);
      AddBillboard(corners, source->cam_from_world_rotation().transpose().col(2),
                   &batches.billboard);
    }
  }
  return batches;
}

// Uploads the source image unless it is the one uploaded last: the same object (its
// identity, not its address, which repeats between same-sized images) and size.
void Scene3dRenderer::Impl::UploadBillboard(const Image& image, std::uint64_t image_id) {
  if (&image == billboard_source && image_id == billboard_id &&
      image.width == billboard_width && image.height == billboard_height) {
    return;
  }
  billboard.Upload(image);
  billboard_source = &image;
  billboard_id = image_id;
  billboard_width = image.width;
  billboard_height = image.height;
}

void Scene3dRenderer::Impl::DrawOpaque(const OpaqueBatches& batches) {
  Draw(batches.lit, GL_TRIANGLES, 1);
  Draw(batches.flat, GL_TRIANGLES, 0);
  Draw(batches.lines, GL_LINES, 0);
  if (!batches.billboard.empty()) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D,
                  static_cast<GLuint>(reinterpret_cast<std::uintptr_t>(billboard.imgui_id())));
    Draw(batches.billboard, GL_TRIANGLES, 2);
  }
}

void Scene3dRenderer::Impl::DrawLinksOnTop(const std::vector<Scene3d::Link>& links) {
  std::vector<Vertex> lines;
  for (const auto& link : links) AddLine(&lines, link.from, link.to, LinkColor(link.kind));
  glDisable(GL_DEPTH_TEST);
  Draw(lines, GL_LINES, 0);
  glEnable(GL_DEPTH_TEST);
}

// Ghost cuboids far to near, then the symmetry plane, without writing depth.
void Scene3dRenderer::Impl::DrawTranslucent(const Scene3d& scene, std::vector<int> ghosts,
                                            const Eigen::Vector3d& eye,
                                            const Scene3dOptions& options) {
  std::sort(ghosts.begin(), ghosts.end(), [&](int a, int b) {
    return (scene.cuboids[a].cuboid.center - eye).squaredNorm() >
           (scene.cuboids[b].cuboid.center - eye).squaredNorm();
  });
  glDepthMask(GL_FALSE);
  for (int i : ghosts) {
    std::vector<Vertex> faces, edges;
    const SceneCuboid& ghost = scene.cuboids[i];
    AddBoxFaces(&faces, ghost.cuboid, FromImColor(ghost.color, options.ghost_alpha));
    AddBoxEdges(&edges, ghost.cuboid,
                FromImColor(ghost.color, std::min(1.0f, 3.0f * options.ghost_alpha)));
    Draw(faces, GL_TRIANGLES, 1);
    Draw(edges, GL_LINES, 0);
  }
  if (scene.symmetry_plane) {
    Draw(SymmetryPlaneQuad(*scene.symmetry_plane, options.plane_extent), GL_TRIANGLES, 0);
  }
  glDepthMask(GL_TRUE);
}

void Scene3dRenderer::Render(const Scene3d& scene, const OrbitCamera& camera, int width,
                             int height, const Scene3dOptions& options) {
  impl_->RenderView(scene, internal::OrbitView(camera, width, height), true, options);
}

void Scene3dRenderer::RenderFromCamera(const Scene3d& scene, const Camera& camera,
                                       const Scene3dOptions& options, double near_clip,
                                       double far_clip) {
  impl_->RenderView(scene, internal::SourceCameraView(camera, near_clip, far_clip), false,
                    options);
}

void* Scene3dRenderer::imgui_id() const {
  return reinterpret_cast<void*>(static_cast<std::uintptr_t>(impl_->target.color_texture));
}

Image Scene3dRenderer::Capture() const {
  const auto& target = impl_->target;
  Image image(target.width, target.height, 4);
  if (target.framebuffer == 0) return image;
  GLint previous = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &previous);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, target.framebuffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> bottom_up(image.pixels.size());
  glReadPixels(0, 0, target.width, target.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  const size_t row = static_cast<size_t>(target.width) * 4;
  for (int y = 0; y < target.height; ++y) {
    std::memcpy(image.pixels.data() + y * row, bottom_up.data() + (target.height - 1 - y) * row,
                row);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(previous));
  return image;
}

Eigen::AlignedBox3d SceneBounds(const Scene3d& scene) {
  Eigen::AlignedBox3d box;  // empty
  for (const SceneCuboid& item : scene.cuboids) {
    for (const Eigen::Vector3d& corner : item.cuboid.Corners()) box.extend(corner);
  }
  for (const Cuboid& slot : scene.slots) {
    for (const Eigen::Vector3d& corner : slot.Corners()) box.extend(corner);
  }
  for (const Eigen::Vector3d& contact : scene.contacts) box.extend(contact);
  return box;
}

int PickCuboid(const std::vector<SceneCuboid>& cuboids, const Eigen::Vector3d& ray_origin,
               const Eigen::Vector3d& ray_direction) {
  int best = -1;
  double best_t = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < cuboids.size(); ++i) {
    const Eigen::Vector3d lo = cuboids[i].cuboid.min_corner(), hi = cuboids[i].cuboid.max_corner();
    double t_near = -std::numeric_limits<double>::infinity();
    double t_far = std::numeric_limits<double>::infinity();
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (std::abs(ray_direction[a]) < 1e-12) {
        if (ray_origin[a] < lo[a] || ray_origin[a] > hi[a]) miss = true;
        continue;
      }
      double t0 = (lo[a] - ray_origin[a]) / ray_direction[a];
      double t1 = (hi[a] - ray_origin[a]) / ray_direction[a];
      if (t0 > t1) std::swap(t0, t1);
      t_near = std::max(t_near, t0);
      t_far = std::min(t_far, t1);
      if (t_near > t_far) miss = true;
    }
    if (miss || t_far < 0.0) continue;
    const double t = std::max(t_near, 0.0);
    if (t < best_t) {
      best_t = t;
      best = static_cast<int>(i);
    }
  }
  return best;
}

int Scene3dWidget(const char* id, Scene3dRenderer* renderer, const Scene3d& scene,
                  OrbitCamera* camera, const ImVec2& size, const Scene3dOptions& options) {
  ImVec2 extent = size;
  const ImVec2 available = ImGui::GetContentRegionAvail();
  if (extent.x <= 0.0f) extent.x = std::max(16.0f, available.x);
  if (extent.y <= 0.0f) extent.y = std::max(16.0f, available.y);
  const int width = static_cast<int>(extent.x), height = static_cast<int>(extent.y);
  renderer->Render(scene, *camera, width, height, options);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::PushID(id);
  ImGui::InvisibleButton("scene3d", extent,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  ImGui::GetWindowDrawList()->AddImage(renderer->imgui_id(), origin,
                                       ImVec2(origin.x + extent.x, origin.y + extent.y),
                                       ImVec2(0, 1), ImVec2(1, 0));
  const ImGuiIO& io = ImGui::GetIO();
  int hovered = -1;
  if (ImGui::IsItemActive()) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      camera->Orbit(io.MouseDelta.x, io.MouseDelta.y);
    }
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
        ImGui::IsMouseDragging(ImGuiMouseButton_Middle)) {
      camera->Pan(io.MouseDelta.x, io.MouseDelta.y, height);
    }
  }
  if (ImGui::IsItemHovered()) {
    if (io.MouseWheel != 0.0f) camera->Zoom(io.MouseWheel);
    const Eigen::Vector2d pixel(io.MousePos.x - origin.x, io.MousePos.y - origin.y);
    hovered = PickCuboid(scene.cuboids, camera->eye(), camera->RayDirection(pixel, width, height));
  }
  ImGui::PopID();
  return hovered;
}

}  // namespace viewaware::viz
