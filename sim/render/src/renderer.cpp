#include "rearrange/render/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/LU>
#include <stdexcept>
#include <string>

#include "rearrange/render/image_limits.h"

namespace rearrange::render {
namespace {

constexpr std::size_t kDrawsPerFlush = 256;

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform mat3 u_normal_matrix;
out vec3 v_world;
out vec3 v_normal;
void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_view_projection * world;
}
)";

// Phong with one directional light and ambient; u_unlit gives the exact flat colour.
const char* kFragmentShader = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
uniform vec3 u_colour;
uniform int u_unlit;
uniform vec3 u_eye;
uniform vec3 u_light_direction;
out vec4 frag_colour;
void main() {
  if (u_unlit == 1) { frag_colour = vec4(u_colour, 1.0); return; }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 l = normalize(-u_light_direction);
  vec3 v = normalize(u_eye - v_world);
  vec3 h = normalize(l + v);
  float diffuse = max(dot(n, l), 0.0);
  float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 32.0) : 0.0;
  vec3 c = u_colour * (0.35 + 0.65 * diffuse) + vec3(0.2) * specular;
  frag_colour = vec4(min(c, vec3(1.0)), 1.0);
}
)";

GLuint compile(GLenum kind, const char* source) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader compilation failed: ") + log);
  }
  return s;
}

}  // namespace

struct Renderer::Gpu {
  struct Buffers {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;
  };
  GLuint program = 0;
  GLint u_model = -1, u_view_projection = -1, u_normal_matrix = -1, u_colour = -1, u_unlit = -1, u_eye = -1,
        u_light = -1;
  std::vector<Buffers> meshes;
};

Renderer::Renderer(std::unique_ptr<GlContext> context) : context_(std::move(context)), gpu_(std::make_unique<Gpu>()) {
  context_->makeCurrent(16, 16);
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  Gpu& g = *gpu_;
  g.program = glCreateProgram();
  glAttachShader(g.program, vs);
  glAttachShader(g.program, fs);
  glLinkProgram(g.program);
  GLint ok = 0;
  glGetProgramiv(g.program, GL_LINK_STATUS, &ok);
  glDeleteShader(vs);
  glDeleteShader(fs);
  if (!ok) throw std::runtime_error("shader program failed to link");
  g.u_model = glGetUniformLocation(g.program, "u_model");
  g.u_view_projection = glGetUniformLocation(g.program, "u_view_projection");
  g.u_normal_matrix = glGetUniformLocation(g.program, "u_normal_matrix");
  g.u_colour = glGetUniformLocation(g.program, "u_colour");
  g.u_unlit = glGetUniformLocation(g.program, "u_unlit");
  g.u_eye = glGetUniformLocation(g.program, "u_eye");
  g.u_light = glGetUniformLocation(g.program, "u_light_direction");
}

Renderer::~Renderer() {
  for (auto& b : gpu_->meshes) {
    glDeleteBuffers(1, &b.vbo);
    glDeleteBuffers(1, &b.ebo);
    glDeleteVertexArrays(1, &b.vao);
  }
  glDeleteProgram(gpu_->program);
}

std::string Renderer::description() const { return context_->description(); }

MeshId Renderer::upload(const Mesh& mesh) {
  Gpu::Buffers b;
  std::vector<float> interleaved;
  interleaved.reserve(mesh.positions.size() * 6);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) interleaved.push_back(mesh.positions[i][k]);
    for (int k = 0; k < 3; ++k) interleaved.push_back(mesh.normals[i][k]);
  }
  glGenVertexArrays(1, &b.vao);
  glBindVertexArray(b.vao);
  glGenBuffers(1, &b.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(),
               GL_STATIC_DRAW);
  glGenBuffers(1, &b.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(unsigned)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  b.count = static_cast<GLsizei>(mesh.indices.size());
  gpu_->meshes.push_back(b);
  return static_cast<MeshId>(gpu_->meshes.size() - 1);
}

Image Renderer::render(const std::vector<DrawItem>& items, const Camera& camera, const RenderOptions& options) {
  const bool id = options.shading == Shading::kFlatId;
  const int k = id ? 1 : std::max(1, options.supersample);
  const std::int64_t w64 = std::int64_t{camera.width} * k, h64 = std::int64_t{camera.height} * k;
  // callers check sizes against image_limits.h up front; this keeps a missed check from
  // becoming a bad_alloc or an OSMesa failure
  const std::int64_t side = id ? kMaxIdImageSide : 2 * kMaxImageSide;
  const std::int64_t pixels = id ? kMaxIdImagePixels : 4 * kMaxImagePixels;
  if (camera.width < 1 || camera.height < 1 || w64 > side || h64 > side || w64 * h64 > pixels)
    throw std::invalid_argument("Renderer::render: " + std::to_string(w64) + " x " + std::to_string(h64) +
                                " pixels is beyond the limits of image_limits.h");
  const int w = static_cast<int>(w64), h = static_cast<int>(h64);
  context_->makeCurrent(w, h);
  Gpu& g = *gpu_;
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glClearColor(options.background.r / 255.0f, options.background.g / 255.0f, options.background.b / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(g.program);
  const Eigen::Matrix4f vp = camera.projection * camera.view;
  glUniformMatrix4fv(g.u_view_projection, 1, GL_FALSE, vp.data());
  glUniform3fv(g.u_eye, 1, camera.eye.data());
  // light from high above the far right corner, where the three-quarter camera stands
  const Eigen::Vector3f light = Eigen::Vector3f(-0.35f, -0.5f, -1.0f).normalized();
  glUniform3fv(g.u_light, 1, light.data());
  std::size_t drawn = 0;
  for (const DrawItem& item : items) {
    if (item.mesh < 0 || item.mesh >= static_cast<MeshId>(g.meshes.size()))
      throw std::invalid_argument("Renderer::render: unknown mesh id");
    const Eigen::Matrix3f normal = item.model.topLeftCorner<3, 3>().inverse().transpose();
    glUniformMatrix4fv(g.u_model, 1, GL_FALSE, item.model.data());
    glUniformMatrix3fv(g.u_normal_matrix, 1, GL_FALSE, normal.data());
    const Eigen::Vector3f c(item.colour.r / 255.0f, item.colour.g / 255.0f, item.colour.b / 255.0f);
    glUniform3fv(g.u_colour, 1, c.data());
    glUniform1i(g.u_unlit, (id || item.unlit) ? 1 : 0);
    glBindVertexArray(g.meshes[item.mesh].vao);
    glDrawElements(GL_TRIANGLES, g.meshes[item.mesh].count, GL_UNSIGNED_INT, nullptr);
    // llvmpipe queues every draw of a frame until it is flushed: flush in batches so that a
    // frame of many items (plan diagrams of long plans) stays within a bounded queue
    if (++drawn % kDrawsPerFlush == 0) glFlush();
  }
  glBindVertexArray(0);
  glFinish();
  const std::uint8_t* rgba = context_->rgba();
  Image out(camera.width, camera.height);
  // average k x k blocks (k = 1: plain copy)
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      int acc[3] = {0, 0, 0};
      for (int dy = 0; dy < k; ++dy)
        for (int dx = 0; dx < k; ++dx) {
          const std::size_t i = (static_cast<std::size_t>(y * k + dy) * w + (x * k + dx)) * 4;
          for (int c = 0; c < 3; ++c) acc[c] += rgba[i + c];
        }
      const int n = k * k;
      out.set(x, y, Rgb{static_cast<std::uint8_t>((acc[0] + n / 2) / n), static_cast<std::uint8_t>((acc[1] + n / 2) / n),
                        static_cast<std::uint8_t>((acc[2] + n / 2) / n)});
    }
  return out;
}

}  // namespace rearrange::render
