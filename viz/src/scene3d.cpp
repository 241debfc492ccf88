#include "viewaware/viz/scene3d.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "gl.h"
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

void Scene3dRenderer::Render(const Scene3d& scene, const OrbitCamera& camera, int width,
                             int height, const Scene3dOptions& options) {
  Impl& impl = *impl_;
  GLint previous_framebuffer = 0;
  GLint previous_viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous_framebuffer);
  glGetIntegerv(GL_VIEWPORT, previous_viewport);
  GLint previous_program = 0, previous_vao = 0, previous_texture = 0;
  glGetIntegerv(GL_CURRENT_PROGRAM, &previous_program);
  glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &previous_vao);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous_texture);

  impl.target.Resize(std::max(1, width), std::max(1, height));
  glBindFramebuffer(GL_FRAMEBUFFER, impl.target.framebuffer);
  glViewport(0, 0, impl.target.width, impl.target.height);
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

  const double aspect = static_cast<double>(impl.target.width) / impl.target.height;
  const Eigen::Matrix4f clip_from_world = camera.ProjectionMatrix(aspect) * camera.ViewMatrix();
  glUseProgram(impl.program);
  glUniformMatrix4fv(impl.clip_from_world, 1, GL_FALSE, clip_from_world.data());
  const Eigen::Vector3f light = options.light_direction.normalized().cast<float>();
  glUniform3f(impl.light, light.x(), light.y(), light.z());
  glUniform1i(impl.texture_unit, 0);
  glBindVertexArray(impl.vao);

  std::vector<Vertex> lines, lit, flat;
  // Ground grid, with the world axes drawn over it.
  if (options.show_grid && options.grid_step > 0.0) {
    const int n = static_cast<int>(std::floor(options.grid_extent / options.grid_step + 1e-9));
    const double e = n * options.grid_step;
    for (int i = -n; i <= n; ++i) {
      const double s = i * options.grid_step;
      const Rgba c = (i % 5 == 0) ? Rgba{0.42f, 0.44f, 0.48f, 1.0f}
                                  : Rgba{0.27f, 0.28f, 0.31f, 1.0f};
      AddLine(&lines, {s, -e, 0.0}, {s, e, 0.0}, c);
      AddLine(&lines, {-e, s, 0.0}, {e, s, 0.0}, c);
    }
  }
  AddLine(&lines, {0, 0, 0.001}, {0.3, 0, 0.001}, {0.9f, 0.2f, 0.2f, 1.0f});
  AddLine(&lines, {0, 0, 0.001}, {0, 0.3, 0.001}, {0.2f, 0.8f, 0.25f, 1.0f});
  AddLine(&lines, {0, 0, 0.001}, {0, 0, 0.3}, {0.25f, 0.45f, 1.0f, 1.0f});

  std::vector<int> ghosts;
  for (size_t i = 0; i < scene.cuboids.size(); ++i) {
    const SceneCuboid& item = scene.cuboids[i];
    const Rgba color = FromImColor(item.color);
    switch (item.style) {
      case CuboidStyle::kSolid: AddBoxFaces(&lit, item.cuboid, color); break;
      case CuboidStyle::kWireframe: AddBoxEdges(&lines, item.cuboid, color); break;
      case CuboidStyle::kSolidWireframe:
        AddBoxFaces(&lit, item.cuboid, color);
        AddBoxEdges(&lines, item.cuboid, Darker(color, 0.45f));
        break;
      case CuboidStyle::kGhost: ghosts.push_back(static_cast<int>(i)); break;
    }
  }
  for (const Cuboid& slot : scene.slots) {
    AddBoxFaces(&lit, slot, {0.9f, 0.12f, 0.1f, 1.0f});
    AddBoxEdges(&lines, slot, {0.4f, 0.05f, 0.05f, 1.0f});
  }
  for (const Eigen::Vector3d& contact : scene.contacts) {
    const int segments = 20;
    const Rgba c{1.0f, 0.9f, 0.15f, 1.0f};
    for (int k = 0; k < segments; ++k) {
      const double a0 = 2.0 * kPi * k / segments, a1 = 2.0 * kPi * (k + 1) / segments;
      const Eigen::Vector3d p0 =
          contact + options.contact_radius * Eigen::Vector3d(std::cos(a0), std::sin(a0), 0.0);
      const Eigen::Vector3d p1 =
          contact + options.contact_radius * Eigen::Vector3d(std::cos(a1), std::sin(a1), 0.0);
      for (const Eigen::Vector3d* p : {&contact, &p0, &p1}) {
        flat.push_back(MakeVertex(*p, Eigen::Vector3d::UnitZ(), c));
      }
    }
  }

  // The source camera's frustum and its image.
  std::vector<Vertex> billboard;
  if (scene.source_camera && scene.source_camera->IsFinite() && scene.source_camera->width > 0) {
    const Camera& source = *scene.source_camera;
    const Eigen::Vector3d apex = source.camera_center_in_world();
    const Eigen::Vector3d axis = source.cam_from_world_rotation().transpose().col(2);
    const double w = source.width, h = source.height;
    const Eigen::Vector2d pixels[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
    Eigen::Vector3d corners[4];
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d ray = source.RayDirectionInWorld(pixels[k]);
      corners[k] = apex + ray * (options.frustum_depth / ray.dot(axis));
    }
    const Rgba c{0.95f, 0.95f, 0.6f, 1.0f};
    for (int k = 0; k < 4; ++k) {
      AddLine(&lines, apex, corners[k], c);
      AddLine(&lines, corners[k], corners[(k + 1) % 4], c);
    }
    if (scene.source_image != nullptr && !scene.source_image->empty()) {
      const Image* image = scene.source_image;
      if (image != impl.billboard_source || scene.source_image_id != impl.billboard_id ||
          image->width != impl.billboard_width || image->height != impl.billboard_height) {
        impl.billboard.Upload(*image);
        impl.billboard_source = image;
        impl.billboard_id = scene.source_image_id;
        impl.billboard_width = image->width;
        impl.billboard_height = image->height;
      }
      const Rgba white{1.0f, 1.0f, 1.0f, 1.0f};
      const float uvs[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (int k : {0, 1, 2, 0, 2, 3}) {
        billboard.push_back(MakeVertex(corners[k], axis, white, uvs[k][0], uvs[k][1]));
      }
    }
  }

  impl.Draw(lit, GL_TRIANGLES, 1);
  impl.Draw(flat, GL_TRIANGLES, 0);
  impl.Draw(lines, GL_LINES, 0);
  if (!billboard.empty()) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D,
                  static_cast<GLuint>(reinterpret_cast<std::uintptr_t>(impl.billboard.imgui_id())));
    impl.Draw(billboard, GL_TRIANGLES, 2);
  }

  // Constraint links over everything.
  std::vector<Vertex> links;
  for (const auto& link : scene.links) AddLine(&links, link.from, link.to, LinkColor(link.kind));
  glDisable(GL_DEPTH_TEST);
  impl.Draw(links, GL_LINES, 0);
  glEnable(GL_DEPTH_TEST);

  // Translucent things last, far to near, without writing depth.
  const Eigen::Vector3d eye = camera.eye();
  std::sort(ghosts.begin(), ghosts.end(), [&](int a, int b) {
    return (scene.cuboids[a].cuboid.center - eye).squaredNorm() >
           (scene.cuboids[b].cuboid.center - eye).squaredNorm();
  });
  glDepthMask(GL_FALSE);
  for (int i : ghosts) {
    std::vector<Vertex> faces, edges;
    const Rgba color = FromImColor(scene.cuboids[i].color, options.ghost_alpha);
    AddBoxFaces(&faces, scene.cuboids[i].cuboid, color);
    AddBoxEdges(&edges, scene.cuboids[i].cuboid,
                FromImColor(scene.cuboids[i].color, std::min(1.0f, 3.0f * options.ghost_alpha)));
    impl.Draw(faces, GL_TRIANGLES, 1);
    impl.Draw(edges, GL_LINES, 0);
  }
  if (scene.symmetry_plane) {
    const double e = options.plane_extent;
    std::vector<Vertex> quad;
    const Rgba c{0.95f, 0.3f, 0.9f, 0.18f};
    switch (*scene.symmetry_plane) {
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
    impl.Draw(quad, GL_TRIANGLES, 0);
  }
  glDepthMask(GL_TRUE);

  glDisable(GL_POLYGON_OFFSET_FILL);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(static_cast<GLuint>(previous_program));
  glBindVertexArray(static_cast<GLuint>(previous_vao));
  glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(previous_texture));
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous_framebuffer));
  glViewport(previous_viewport[0], previous_viewport[1], previous_viewport[2],
             previous_viewport[3]);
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
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) camera->Orbit(io.MouseDelta.x, io.MouseDelta.y);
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
