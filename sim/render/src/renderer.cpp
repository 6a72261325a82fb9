#include "rearrange/render/renderer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "rearrange/render/image_limits.h"

namespace rearrange::render {
namespace {

constexpr std::size_t kDrawsPerFlush = 256;

// Per item: model matrix (4 columns), normal matrix (3 columns), colour, unlit flag.
constexpr int kInstanceFloats = 16 + 9 + 3 + 1;
constexpr GLuint kModelAttribute = 2, kNormalAttribute = 6, kColourAttribute = 9, kUnlitAttribute = 10;

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in mat4 i_model;
layout(location = 6) in mat3 i_normal_matrix;
layout(location = 9) in vec3 i_colour;
layout(location = 10) in float i_unlit;
uniform mat4 u_view_projection;
out vec3 v_world;
out vec3 v_normal;
flat out vec3 v_colour;
flat out int v_unlit;
void main() {
  vec4 world = i_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = i_normal_matrix * a_normal;
  v_colour = i_colour;
  v_unlit = i_unlit > 0.5 ? 1 : 0;
  gl_Position = u_view_projection * world;
}
)";

// Phong with one directional light and ambient; unlit items get the exact flat colour.
const char* kFragmentShader = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
flat in vec3 v_colour;
flat in int v_unlit;
uniform vec3 u_eye;
uniform vec3 u_light_direction;
out vec4 frag_colour;
void main() {
  if (v_unlit == 1) { frag_colour = vec4(v_colour, 1.0); return; }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 l = normalize(-u_light_direction);
  vec3 v = normalize(u_eye - v_world);
  vec3 h = normalize(l + v);
  float diffuse = max(dot(n, l), 0.0);
  float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 32.0) : 0.0;
  vec3 c = v_colour * (0.35 + 0.65 * diffuse) + vec3(0.2) * specular;
  frag_colour = vec4(min(c, vec3(1.0)), 1.0);
}
)";

// Whether every edge of the mesh (vertices welded by position) is shared by exactly two
// triangles that cross it in opposite directions, and the enclosed volume is positive: then
// its back faces are always behind its front faces (from outside) and can be culled.
// Positions are welded on a grid of 1e-5 of the mesh's size (a seam's two ends differ in the
// last bits); a weld the grid misses only leaves the mesh unculled.
bool closedOutward(const Mesh& m, float size) {
  const double cell = std::max(1e-12, 1e-5 * size);
  std::map<std::tuple<long long, long long, long long>, unsigned> weld;
  std::vector<unsigned> id(m.positions.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const auto q = [&](int k) { return std::llround(m.positions[i][k] / cell); };
    id[i] = weld.emplace(std::make_tuple(q(0), q(1), q(2)), static_cast<unsigned>(weld.size())).first->second;
  }
  std::map<std::pair<unsigned, unsigned>, int> directed;
  double volume = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const unsigned v[3] = {id[m.indices[t]], id[m.indices[t + 1]], id[m.indices[t + 2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;  // degenerate: draws nothing
    for (int k = 0; k < 3; ++k)
      if (++directed[{v[k], v[(k + 1) % 3]}] > 1) return false;
    const Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>(), b = m.positions[m.indices[t + 1]].cast<double>(),
                          c = m.positions[m.indices[t + 2]].cast<double>();
    volume += a.dot(b.cross(c));
  }
  if (directed.empty()) return false;
  for (const auto& [edge, n] : directed)
    if (directed.find({edge.second, edge.first}) == directed.end()) return false;
  return volume > 0;
}

}  // namespace

// The GL entry points the renderer uses, taken from its context (gl_context.h).
#define REARRANGE_GL_FUNCTIONS(X)                                                                       \
  X(glAttachShader) X(glBindBuffer) X(glBindVertexArray) X(glBufferData) X(glClear) X(glClearColor)      \
  X(glCompileShader) X(glCreateProgram) X(glCreateShader) X(glCullFace) X(glDeleteBuffers)              \
  X(glDeleteProgram) X(glDeleteShader) X(glDeleteVertexArrays) X(glDepthFunc) X(glDisable)              \
  X(glDrawElementsInstanced) X(glEnable) X(glEnableVertexAttribArray) X(glFinish) X(glFlush)            \
  X(glFrontFace) X(glGenBuffers) X(glGenVertexArrays) X(glGetProgramiv) X(glGetShaderInfoLog)           \
  X(glGetShaderiv) X(glGetUniformLocation) X(glLinkProgram) X(glShaderSource) X(glUniform3fv)           \
  X(glUniformMatrix4fv) X(glUseProgram) X(glVertexAttribDivisor) X(glVertexAttribPointer) X(glViewport)

struct Renderer::Gpu {
#define REARRANGE_GL_DECLARE(name) decltype(&::name) name = nullptr;
  REARRANGE_GL_FUNCTIONS(REARRANGE_GL_DECLARE)
#undef REARRANGE_GL_DECLARE

  struct Buffers {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();  // bounding sphere, mesh frame
    float radius = 0;
    bool closed = false;  // back faces may be culled
  };
  GLuint program = 0, instances = 0;
  GLint u_view_projection = -1, u_eye = -1, u_light = -1;
  std::vector<Buffers> meshes;
  std::vector<float> instance_data;  // scratch, reused
  int width = 16, height = 16;       // the colour buffer's size (uploads keep it)

  void load(const GlContext& context) {
#define REARRANGE_GL_LOAD(name)                                                                 \
  name = reinterpret_cast<decltype(name)>(context.procAddress(#name));                         \
  if (!name) throw std::runtime_error(context.description() + ": no GL entry point " #name);
    REARRANGE_GL_FUNCTIONS(REARRANGE_GL_LOAD)
#undef REARRANGE_GL_LOAD
  }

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

  // Points the per-item attributes of the bound vertex array at item `first` of the instance buffer.
  void pointInstances(std::size_t first) {
    const GLsizei stride = kInstanceFloats * sizeof(float);
    const auto at = [&](int floats) {
      return reinterpret_cast<void*>((first * kInstanceFloats + floats) * sizeof(float));
    };
    glBindBuffer(GL_ARRAY_BUFFER, instances);
    for (GLuint c = 0; c < 4; ++c) glVertexAttribPointer(kModelAttribute + c, 4, GL_FLOAT, GL_FALSE, stride, at(4 * c));
    for (GLuint c = 0; c < 3; ++c)
      glVertexAttribPointer(kNormalAttribute + c, 3, GL_FLOAT, GL_FALSE, stride, at(16 + 3 * c));
    glVertexAttribPointer(kColourAttribute, 3, GL_FLOAT, GL_FALSE, stride, at(25));
    glVertexAttribPointer(kUnlitAttribute, 1, GL_FLOAT, GL_FALSE, stride, at(28));
  }
};

Renderer::Renderer(std::unique_ptr<GlContext> context) : context_(std::move(context)), gpu_(std::make_unique<Gpu>()) {
  Gpu& g = *gpu_;
  g.load(*context_);
  context_->makeCurrent(16, 16);
  const GLuint vs = g.compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = g.compile(GL_FRAGMENT_SHADER, kFragmentShader);
  g.program = g.glCreateProgram();
  g.glAttachShader(g.program, vs);
  g.glAttachShader(g.program, fs);
  g.glLinkProgram(g.program);
  GLint ok = 0;
  g.glGetProgramiv(g.program, GL_LINK_STATUS, &ok);
  g.glDeleteShader(vs);
  g.glDeleteShader(fs);
  if (!ok) throw std::runtime_error("shader program failed to link");
  g.u_view_projection = g.glGetUniformLocation(g.program, "u_view_projection");
  g.u_eye = g.glGetUniformLocation(g.program, "u_eye");
  g.u_light = g.glGetUniformLocation(g.program, "u_light_direction");
  g.glGenBuffers(1, &g.instances);
  // state that never changes: set once, not per frame
  g.glEnable(GL_DEPTH_TEST);
  g.glDepthFunc(GL_LEQUAL);
  g.glDisable(GL_BLEND);
  g.glDisable(GL_DITHER);
  g.glFrontFace(GL_CCW);
  g.glCullFace(GL_BACK);
  g.glUseProgram(g.program);
}

Renderer::~Renderer() {
  Gpu& g = *gpu_;
  try {
    context_->makeCurrent(g.width, g.height);
  } catch (const std::exception&) {
    return;  // the context is gone with its objects
  }
  for (auto& b : g.meshes) {
    g.glDeleteBuffers(1, &b.vbo);
    g.glDeleteBuffers(1, &b.ebo);
    g.glDeleteVertexArrays(1, &b.vao);
  }
  g.glDeleteBuffers(1, &g.instances);
  g.glDeleteProgram(g.program);
}

std::string Renderer::description() const { return context_->description(); }
GlBackend Renderer::backend() const { return context_->backend(); }

MeshId Renderer::upload(const Mesh& mesh) {
  Gpu& g = *gpu_;
  context_->makeCurrent(g.width, g.height);
  Gpu::Buffers b;
  std::vector<float> interleaved;
  interleaved.reserve(mesh.positions.size() * 6);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(0), hi = Eigen::Vector3f::Constant(0);
  if (!mesh.positions.empty()) lo = hi = mesh.positions.front();
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) interleaved.push_back(mesh.positions[i][k]);
    for (int k = 0; k < 3; ++k) interleaved.push_back(mesh.normals[i][k]);
    lo = lo.cwiseMin(mesh.positions[i]);
    hi = hi.cwiseMax(mesh.positions[i]);
  }
  b.centre = (lo + hi) / 2;
  for (const Eigen::Vector3f& p : mesh.positions) b.radius = std::max(b.radius, (p - b.centre).norm());
  b.closed = closedOutward(mesh, b.radius);
  g.glGenVertexArrays(1, &b.vao);
  g.glBindVertexArray(b.vao);
  g.glGenBuffers(1, &b.vbo);
  g.glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  g.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(),
                 GL_STATIC_DRAW);
  g.glGenBuffers(1, &b.ebo);
  g.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ebo);
  g.glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(unsigned)),
                 mesh.indices.data(), GL_STATIC_DRAW);
  g.glEnableVertexAttribArray(0);
  g.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  g.glEnableVertexAttribArray(1);
  g.glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  for (GLuint a = kModelAttribute; a <= kUnlitAttribute; ++a) {
    g.glEnableVertexAttribArray(a);
    g.glVertexAttribDivisor(a, 1);
  }
  g.pointInstances(0);
  g.glBindVertexArray(0);
  b.count = static_cast<GLsizei>(mesh.indices.size());
  g.meshes.push_back(b);
  return static_cast<MeshId>(g.meshes.size() - 1);
}

Image Renderer::render(const std::vector<DrawItem>& items, const Camera& camera, const RenderOptions& options) {
  const bool id = options.shading == Shading::kFlatId;
  const int k = id ? 1 : std::max(1, options.supersample);
  const std::int64_t w64 = std::int64_t{camera.width} * k, h64 = std::int64_t{camera.height} * k;
  // callers check sizes against image_limits.h up front; this keeps a missed check from
  // becoming a bad_alloc or a GL failure
  const std::int64_t side = id ? kMaxIdImageSide : 2 * kMaxImageSide;
  const std::int64_t pixels = id ? kMaxIdImagePixels : 4 * kMaxImagePixels;
  if (camera.width < 1 || camera.height < 1 || w64 > side || h64 > side || w64 * h64 > pixels)
    throw std::invalid_argument("Renderer::render: " + std::to_string(w64) + " x " + std::to_string(h64) +
                                " pixels is beyond the limits of image_limits.h");
  Gpu& g = *gpu_;
  for (const DrawItem& item : items)
    if (item.mesh < 0 || item.mesh >= static_cast<MeshId>(g.meshes.size()))
      throw std::invalid_argument("Renderer::render: unknown mesh id");
  const int w = static_cast<int>(w64), h = static_cast<int>(h64);
  context_->makeCurrent(w, h);
  g.width = w;
  g.height = h;
  g.glViewport(0, 0, w, h);
  g.glClearColor(options.background.r / 255.0f, options.background.g / 255.0f, options.background.b / 255.0f, 1.0f);
  g.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  const Eigen::Matrix4f vp = camera.projection * camera.view;
  g.glUniformMatrix4fv(g.u_view_projection, 1, GL_FALSE, vp.data());
  g.glUniform3fv(g.u_eye, 1, camera.eye.data());
  // light from high above the far right corner, where the three-quarter camera stands
  const Eigen::Vector3f light = Eigen::Vector3f(-0.35f, -0.5f, -1.0f).normalized();
  g.glUniform3fv(g.u_light, 1, light.data());

  // Frustum culling: an item whose bounding sphere lies wholly outside one of the six clip
  // planes (rows of P * V combined, Gribb and Hartmann) draws no pixel and is left out.
  Eigen::Matrix<float, 6, 4> planes;
  for (int r = 0; r < 3; ++r) {
    planes.row(2 * r) = vp.row(3) + vp.row(r);
    planes.row(2 * r + 1) = vp.row(3) - vp.row(r);
  }
  for (int p = 0; p < 6; ++p) planes.row(p) /= planes.row(p).head<3>().norm();

  // The items kept, in order: consecutive items of one mesh and one culling mode become one
  // instanced draw, which rasterises them in the same order as separate draws would.
  struct Run {
    MeshId mesh;
    bool cull;
    std::size_t first, count;
  };
  std::vector<Run> runs;
  std::vector<float>& data = g.instance_data;
  data.clear();
  std::size_t kept = 0;
  for (const DrawItem& item : items) {
    const Gpu::Buffers& mesh = g.meshes[item.mesh];
    const Eigen::Matrix3f linear = item.model.topLeftCorner<3, 3>();
    const Eigen::Vector4f centre = item.model * Eigen::Vector4f(mesh.centre.x(), mesh.centre.y(), mesh.centre.z(), 1);
    const float radius = mesh.radius * linear.colwise().norm().maxCoeff();
    if (((planes * centre).array() < -radius).any()) continue;
    const float det = linear.determinant();
    // a mirroring model turns the winding round: drawn without culling
    const bool cull = mesh.closed && det > 0;
    if (runs.empty() || runs.back().mesh != item.mesh || runs.back().cull != cull ||
        runs.back().count == kDrawsPerFlush)
      runs.push_back({item.mesh, cull, kept, 0});
    ++runs.back().count;
    ++kept;
    const Eigen::Matrix3f normal = linear.inverse().transpose();
    data.insert(data.end(), item.model.data(), item.model.data() + 16);
    data.insert(data.end(), normal.data(), normal.data() + 9);
    data.insert(data.end(), {item.colour.r / 255.0f, item.colour.g / 255.0f, item.colour.b / 255.0f,
                             (id || item.unlit) ? 1.0f : 0.0f});
  }
  g.glBindBuffer(GL_ARRAY_BUFFER, g.instances);
  g.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
  bool culling = false;
  g.glDisable(GL_CULL_FACE);
  std::size_t since_flush = 0;
  for (const Run& run : runs) {
    if (run.cull != culling) {
      culling = run.cull;
      if (culling) g.glEnable(GL_CULL_FACE);
      else g.glDisable(GL_CULL_FACE);
    }
    const Gpu::Buffers& mesh = g.meshes[run.mesh];
    g.glBindVertexArray(mesh.vao);
    g.pointInstances(run.first);
    // llvmpipe queues every draw of a frame until it is flushed: flush in batches so that a
    // frame of many items (plan diagrams of long plans) stays within a bounded queue
    if (since_flush + run.count > kDrawsPerFlush) {
      g.glFlush();
      since_flush = 0;
    }
    g.glDrawElementsInstanced(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(run.count));
    since_flush += run.count;
  }
  g.glBindVertexArray(0);
  g.glFinish();
  const std::uint8_t* rgba = context_->rgba();
  Image out(camera.width, camera.height);
  if (k == 1) {
    const std::size_t n = static_cast<std::size_t>(w) * h;
    std::uint8_t* dst = out.rgb.data();
    for (std::size_t i = 0; i < n; ++i) {
      dst[3 * i] = rgba[4 * i];
      dst[3 * i + 1] = rgba[4 * i + 1];
      dst[3 * i + 2] = rgba[4 * i + 2];
    }
    return out;
  }
  // average k x k blocks
  const int n = k * k;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      int acc[3] = {0, 0, 0};
      for (int dy = 0; dy < k; ++dy)
        for (int dx = 0; dx < k; ++dx) {
          const std::size_t i = (static_cast<std::size_t>(y * k + dy) * w + (x * k + dx)) * 4;
          for (int c = 0; c < 3; ++c) acc[c] += rgba[i + c];
        }
      out.set(x, y, Rgb{static_cast<std::uint8_t>((acc[0] + n / 2) / n), static_cast<std::uint8_t>((acc[1] + n / 2) / n),
                        static_cast<std::uint8_t>((acc[2] + n / 2) / n)});
    }
  return out;
}

}  // namespace rearrange::render
