#include "render/renderer.h"

// libOSMesa is loaded with dlopen when the first Renderer is made (it maps libLLVM, ~40 MB touched at
// load), so a run that never renders never maps it. Every GL function, GL 1.x included, comes through
// OSMesaGetProcAddress; nothing here links against a GL symbol (docs/toolchain.md, trap 8).
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <dlfcn.h>
#include <pwd.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>

#include "core/error.h"
#include "world/fiducial_code.h"
#include "world/mesh.h"

#ifndef FUSELAB_OSMESA_LIBRARY
#define FUSELAB_OSMESA_LIBRARY "libOSMesa.so.8"
#endif

namespace fuselab {
namespace {

// The OSMesa entry points FuseLab uses, from one dlopen'ed library.
struct OsMesaApi {
  using CreateContextAttribs = OSMesaContext (*)(const int*, OSMesaContext);
  using MakeCurrent = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  using GetCurrentContext = OSMesaContext (*)();
  using DestroyContext = void (*)(OSMesaContext);
  using GetProcAddress = OSMESAproc (*)(const char*);
  void* handle = nullptr;
  CreateContextAttribs create_context_attribs = nullptr;
  MakeCurrent make_current = nullptr;
  GetCurrentContext get_current_context = nullptr;
  DestroyContext destroy_context = nullptr;
  GetProcAddress get_proc_address = nullptr;
};

// Opens `library` and looks up the OSMesa functions; throws RunError naming the library (and the
// missing symbol) when it cannot. The handle is closed again on failure.
OsMesaApi open_osmesa(const std::string& library) {
  dlerror();
  OsMesaApi api;
  api.handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!api.handle) {
    const char* why = dlerror();
    throw RunError("OSMesa: cannot load the OSMesa library '" + library + "' (needed to render camera images and snapshots): " +
                   (why ? why : "unknown dlopen error"));
  }
  auto sym = [&](const char* name) {
    dlerror();
    void* p = dlsym(api.handle, name);
    if (!p) {
      dlclose(api.handle);
      throw RunError("OSMesa: the library '" + library + "' has no " + name + " (is it libOSMesa?)");
    }
    return p;
  };
  // POSIX dlsym returns object pointers; converting them to function pointers is what dlsym is for.
  api.create_context_attribs = reinterpret_cast<OsMesaApi::CreateContextAttribs>(sym("OSMesaCreateContextAttribs"));
  api.make_current = reinterpret_cast<OsMesaApi::MakeCurrent>(sym("OSMesaMakeCurrent"));
  api.get_current_context = reinterpret_cast<OsMesaApi::GetCurrentContext>(sym("OSMesaGetCurrentContext"));
  api.destroy_context = reinterpret_cast<OsMesaApi::DestroyContext>(sym("OSMesaDestroyContext"));
  api.get_proc_address = reinterpret_cast<OsMesaApi::GetProcAddress>(sym("OSMesaGetProcAddress"));
  return api;
}

// Whether Mesa can keep its shader disk cache where it looks for it by default: MESA_SHADER_CACHE_DIR,
// else $XDG_CACHE_HOME/mesa_shader_cache, else ~/.cache/mesa_shader_cache with ~ the passwd home of
// getuid() (not $HOME). Made here as Mesa would make it; false where that fails.
bool mesa_cache_writable() {
  namespace fs = std::filesystem;
  fs::path dir;
  if (const char* d = std::getenv("MESA_SHADER_CACHE_DIR"); d && *d) {
    dir = d;
  } else if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) {
    dir = fs::path(x) / "mesa_shader_cache";
  } else {
    const passwd* pw = ::getpwuid(::getuid());
    if (!pw || !pw->pw_dir) return false;
    dir = fs::path(pw->pw_dir) / ".cache" / "mesa_shader_cache";
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  return !ec && ::access(dir.c_str(), W_OK | X_OK) == 0;
}

// The process's OSMesa, loaded at the first call and kept for the process's lifetime (Mesa is never
// unloaded). A failed load throws and is tried again at the next call.
const OsMesaApi& osmesa() {
  static std::mutex mutex;
  static OsMesaApi api;
  std::lock_guard<std::mutex> lock(mutex);
  if (!api.handle) {
    // llvmpipe reads LP_NUM_THREADS when the first context is made. Its default, one rasterizer
    // thread per core, wins in a tight loop of frames but loses in a run, where a frame comes every
    // 0.5 s and waking the sleeping threads costs more than they save (320x240 in a run: 1.10-1.14 ms
    // a frame with 2 threads, 0.96 on the calling thread; docs in renderer.h). Set only when unset.
    if (!std::getenv("LP_NUM_THREADS")) setenv("LP_NUM_THREADS", "0", 0);
    // Where Mesa cannot create its shader cache (a read-only home, or root's home seen from a user
    // namespace), it prints a line on stderr, which would break the one-line error: it goes without.
    if (!std::getenv("MESA_SHADER_CACHE_DISABLE") && !mesa_cache_writable()) setenv("MESA_SHADER_CACHE_DISABLE", "true", 0);
    api = open_osmesa(osmesa_library());
  }
  return api;
}

// GL functions, loaded per context through OSMesaGetProcAddress (GL 1.x ones too: nothing links GL).
#define FUSELAB_GL_FUNCTIONS(X)                                          \
  X(decltype(&::glGetString), glGetString)                               \
  X(decltype(&::glViewport), glViewport)                                 \
  X(decltype(&::glClearColor), glClearColor)                             \
  X(decltype(&::glClearDepth), glClearDepth)                             \
  X(decltype(&::glClear), glClear)                                       \
  X(decltype(&::glEnable), glEnable)                                     \
  X(decltype(&::glDisable), glDisable)                                   \
  X(decltype(&::glDepthFunc), glDepthFunc)                               \
  X(decltype(&::glFinish), glFinish)                                     \
  X(PFNGLCREATESHADERPROC, glCreateShader)                               \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                               \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                             \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                                 \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                       \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                               \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                             \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                               \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                                 \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                               \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)                     \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                             \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                                   \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)                   \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                       \
  X(PFNGLUNIFORM3FVPROC, glUniform3fv)                                   \
  X(PFNGLUNIFORM1FPROC, glUniform1f)                                     \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                                     \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                         \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                         \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)                   \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                                   \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                                   \
  X(PFNGLBUFFERDATAPROC, glBufferData)                                   \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                             \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)         \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)                 \
  X(PFNGLVERTEXATTRIBDIVISORPROC, glVertexAttribDivisor)                 \
  X(PFNGLDRAWELEMENTSINSTANCEDBASEINSTANCEPROC, glDrawElementsInstancedBaseInstance)

struct GlFunctions {
#define FUSELAB_GL_DECLARE(type, name) type name = nullptr;
  FUSELAB_GL_FUNCTIONS(FUSELAB_GL_DECLARE)
#undef FUSELAB_GL_DECLARE
  void load(const OsMesaApi& api) {
#define FUSELAB_GL_LOAD(type, name)                                                     \
  name = reinterpret_cast<type>(api.get_proc_address(#name));                          \
  if (!name) throw RunError("OSMesa: OpenGL function " #name " is not available");
    FUSELAB_GL_FUNCTIONS(FUSELAB_GL_LOAD)
#undef FUSELAB_GL_LOAD
  }
};

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
layout(location = 3) in vec4 i_r0;
layout(location = 4) in vec4 i_r1;
layout(location = 5) in vec4 i_r2;
layout(location = 6) in vec3 i_n0;
layout(location = 7) in vec3 i_n1;
layout(location = 8) in vec3 i_n2;
layout(location = 9) in vec4 i_color;
layout(location = 10) in float i_grid;
uniform mat4 u_view_proj;
out vec3 v_pos_W;
out vec3 v_normal_W;
out vec4 v_color;
flat out float v_grid;
void main() {
  vec4 p = vec4(a_pos, 1.0);
  v_pos_W = vec3(dot(i_r0, p), dot(i_r1, p), dot(i_r2, p));
  v_normal_W = vec3(dot(i_n0, a_normal), dot(i_n1, a_normal), dot(i_n2, a_normal));
  v_color = a_color * i_color;
  v_grid = i_grid;
  gl_Position = u_view_proj * vec4(v_pos_W, 1.0);
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec3 v_pos_W;
in vec3 v_normal_W;
in vec4 v_color;
flat in float v_grid;
uniform vec3 u_eye_W;
uniform vec3 u_view_dir_W;
uniform vec3 u_light_W;
uniform int u_ortho;
uniform float u_grid_spacing;
out vec4 frag_color;
void main() {
  vec3 n = normalize(v_normal_W);
  vec3 to_eye = (u_ortho == 1) ? -u_view_dir_W : normalize(u_eye_W - v_pos_W);
  if (dot(n, to_eye) < 0.0) n = -n;  // two-sided
  float diffuse = max(dot(n, u_light_W), 0.0);
  float head = max(dot(n, to_eye), 0.0);
  vec3 c = v_color.rgb * (0.30 + 0.35 * diffuse + 0.40 * head);
  vec3 h = normalize(u_light_W + to_eye);
  c += vec3(0.06) * pow(max(dot(n, h), 0.0), 32.0);
  if (v_grid > 0.5) {
    vec2 q = v_pos_W.xy / u_grid_spacing;
    vec2 d = abs(fract(q + 0.5) - 0.5) / max(fwidth(q), vec2(1e-6));
    float line = 1.0 - clamp(min(d.x, d.y) - 0.5, 0.0, 1.0);
    c = mix(c, c * 0.55, line);
  }
  frag_color = vec4(min(c, vec3(1.0)), 1.0);
}
)";

// Flat shading (Shading::kFlat): every surface in its own colour, no light, so that a pixel is the
// colour of the surface it shows (the overhead snapshots). The floor grid as in the lit shader. A
// program of its own, so that the lit one (the camera's frames) stays exactly as it is.
const char* kFlatFragmentShader = R"(#version 330 core
in vec3 v_pos_W;
in vec4 v_color;
flat in float v_grid;
uniform float u_grid_spacing;
out vec4 frag_color;
void main() {
  vec3 c = v_color.rgb;
  if (v_grid > 0.5) {
    vec2 q = v_pos_W.xy / u_grid_spacing;
    vec2 d = abs(fract(q + 0.5) - 0.5) / max(fwidth(q), vec2(1e-6));
    float line = 1.0 - clamp(min(d.x, d.y) - 0.5, 0.0, 1.0);
    c = mix(c, c * 0.55, line);
  }
  frag_color = vec4(min(c, vec3(1.0)), 1.0);
}
)";

// Per-instance data: a 3×4 model matrix (rows), the normal matrix (rows), colour, grid flag.
struct Instance {
  float r[12];
  float n[9];
  float color[4];
  float grid;
};
static_assert(sizeof(Instance) == 26 * sizeof(float), "tightly packed instance");

struct Vertex {
  float p[3];
  float n[3];
  float c[4];
};

struct CpuMesh {
  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
};

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei index_count = 0;
};

void add_vertex(CpuMesh& m, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
  m.vertices.push_back({{p.x(), p.y(), p.z()}, {n.x(), n.y(), n.z()}, {1, 1, 1, 1}});
}

CpuMesh unit_box() {
  CpuMesh m;
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = static_cast<float>(sign);
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(m.vertices.size());
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3f p = 0.5f * n;
        p[u] = (k == 1 || k == 2) ? 0.5f : -0.5f;
        p[v] = (k >= 2) ? 0.5f : -0.5f;
        add_vertex(m, p, n);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
  return m;
}

// Radius 1, length 1 along z, centred.
CpuMesh unit_cylinder(int segments) {
  CpuMesh m;
  const float two_pi = static_cast<float>(2.0 * kPi);
  for (int i = 0; i <= segments; ++i) {
    const float a = two_pi * static_cast<float>(i) / static_cast<float>(segments);
    const Eigen::Vector3f n(std::cos(a), std::sin(a), 0.0f);
    add_vertex(m, Eigen::Vector3f(n.x(), n.y(), -0.5f), n);
    add_vertex(m, Eigen::Vector3f(n.x(), n.y(), 0.5f), n);
  }
  for (int i = 0; i < segments; ++i) {
    const auto b = static_cast<std::uint32_t>(2 * i);
    for (std::uint32_t k : {0u, 2u, 3u, 0u, 3u, 1u}) m.indices.push_back(b + k);
  }
  for (int cap = -1; cap <= 1; cap += 2) {
    const Eigen::Vector3f n(0, 0, static_cast<float>(cap));
    const auto centre = static_cast<std::uint32_t>(m.vertices.size());
    add_vertex(m, Eigen::Vector3f(0, 0, 0.5f * static_cast<float>(cap)), n);
    for (int i = 0; i <= segments; ++i) {
      const float a = two_pi * static_cast<float>(i) / static_cast<float>(segments);
      add_vertex(m, Eigen::Vector3f(std::cos(a), std::sin(a), 0.5f * static_cast<float>(cap)), n);
    }
    for (int i = 0; i < segments; ++i) {
      m.indices.push_back(centre);
      m.indices.push_back(centre + 1 + static_cast<std::uint32_t>(i));
      m.indices.push_back(centre + 2 + static_cast<std::uint32_t>(i));
    }
  }
  return m;
}

CpuMesh unit_sphere(int stacks, int slices) {
  CpuMesh m;
  for (int i = 0; i <= stacks; ++i) {
    const double th = kPi * i / stacks;
    for (int j = 0; j <= slices; ++j) {
      const double ph = 2.0 * kPi * j / slices;
      const Eigen::Vector3f n(static_cast<float>(std::sin(th) * std::cos(ph)), static_cast<float>(std::sin(th) * std::sin(ph)),
                              static_cast<float>(std::cos(th)));
      add_vertex(m, n, n);
    }
  }
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const auto a = static_cast<std::uint32_t>(i * (slices + 1) + j);
      const auto b = a + static_cast<std::uint32_t>(slices + 1);
      for (std::uint32_t k : {a, b, a + 1, a + 1, b, b + 1}) m.indices.push_back(k);
    }
  return m;
}

CpuMesh unit_plane() {
  CpuMesh m;
  const Eigen::Vector3f n(0, 0, 1);
  add_vertex(m, {-0.5f, -0.5f, 0}, n);
  add_vertex(m, {0.5f, -0.5f, 0}, n);
  add_vertex(m, {0.5f, 0.5f, 0}, n);
  add_vertex(m, {-0.5f, 0.5f, 0}, n);
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

CpuMesh from_triangle_mesh(const TriangleMesh& t) {
  CpuMesh m;
  m.vertices.resize(t.vertices.size());
  for (std::size_t i = 0; i < t.vertices.size(); ++i) {
    Vertex& v = m.vertices[i];
    for (int k = 0; k < 3; ++k) {
      v.p[k] = t.vertices[i][k];
      v.n[k] = i < t.normals.size() ? t.normals[i][k] : (k == 2 ? 1.0f : 0.0f);
    }
    const Rgba c = (t.has_material_color && i < t.colors.size()) ? t.colors[i] : Rgba{1, 1, 1, 1};
    for (int k = 0; k < 4; ++k) v.c[k] = c[static_cast<std::size_t>(k)];
  }
  m.indices = t.indices;
  return m;
}

Eigen::Matrix4f perspective_matrix(double hfov, double aspect, double n, double f) {
  const double sx = 1.0 / std::tan(0.5 * hfov);
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = sx;
  P(1, 1) = sx * aspect;
  P(2, 2) = (f + n) / (n - f);
  P(2, 3) = 2.0 * f * n / (n - f);
  P(3, 2) = -1.0;
  return P.cast<float>();
}

}  // namespace

struct Renderer::Impl {
  const OsMesaApi* api = nullptr;
  OSMesaContext ctx = nullptr;
  GlFunctions gl;
  std::vector<std::uint8_t> buffer;  // RGBA, bottom-up rows
  int buf_w = 0, buf_h = 0;
  GLuint program = 0;
  GLint u_view_proj = -1, u_eye = -1, u_view_dir = -1, u_light = -1, u_ortho = -1, u_grid = -1;
  GLuint flat_program = 0;  // built at the first flat render
  GLint flat_u_view_proj = -1, flat_u_grid = -1;
  GLuint instance_vbo = 0;
  std::map<std::string, GpuMesh> meshes;
  std::vector<Instance> instances;

  void make_current(int w, int h) {
    if (w != buf_w || h != buf_h || buffer.empty()) {
      buffer.assign(4 * static_cast<std::size_t>(w) * h, 0);
      buf_w = w;
      buf_h = h;
      if (!api->make_current(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h))
        throw RunError("OSMesa: cannot make the context current");
    } else if (api->get_current_context() != ctx) {
      if (!api->make_current(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h))
        throw RunError("OSMesa: cannot make the context current");
    }
  }

  GLuint compile(GLenum type, const char* src) {
    GLuint s = gl.glCreateShader(type);
    gl.glShaderSource(s, 1, &src, nullptr);
    gl.glCompileShader(s);
    GLint ok = 0;
    gl.glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048];
      gl.glGetShaderInfoLog(s, sizeof log, nullptr, log);
      throw RunError(std::string("OSMesa: shader compile failed: ") + log);
    }
    return s;
  }

  GLuint link(const char* fragment_shader) {
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment_shader);
    const GLuint p = gl.glCreateProgram();
    gl.glAttachShader(p, vs);
    gl.glAttachShader(p, fs);
    gl.glLinkProgram(p);
    GLint ok = 0;
    gl.glGetProgramiv(p, GL_LINK_STATUS, &ok);
    gl.glDeleteShader(vs);
    gl.glDeleteShader(fs);
    if (!ok) {
      char log[2048];
      gl.glGetProgramInfoLog(p, sizeof log, nullptr, log);
      gl.glDeleteProgram(p);
      throw RunError(std::string("OSMesa: shader link failed: ") + log);
    }
    return p;
  }

  void build_flat_program() {
    if (flat_program) return;
    flat_program = link(kFlatFragmentShader);
    flat_u_view_proj = gl.glGetUniformLocation(flat_program, "u_view_proj");
    flat_u_grid = gl.glGetUniformLocation(flat_program, "u_grid_spacing");
  }

  void build_program() {
    program = link(kFragmentShader);
    u_view_proj = gl.glGetUniformLocation(program, "u_view_proj");
    u_eye = gl.glGetUniformLocation(program, "u_eye_W");
    u_view_dir = gl.glGetUniformLocation(program, "u_view_dir_W");
    u_light = gl.glGetUniformLocation(program, "u_light_W");
    u_ortho = gl.glGetUniformLocation(program, "u_ortho");
    u_grid = gl.glGetUniformLocation(program, "u_grid_spacing");
  }

  GpuMesh upload(const CpuMesh& m) {
    GpuMesh g;
    gl.glGenVertexArrays(1, &g.vao);
    gl.glBindVertexArray(g.vao);
    gl.glGenBuffers(1, &g.vbo);
    gl.glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    gl.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.vertices.size() * sizeof(Vertex)), m.vertices.data(),
                    GL_STATIC_DRAW);
    const auto vstride = static_cast<GLsizei>(sizeof(Vertex));
    gl.glEnableVertexAttribArray(0);
    gl.glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, vstride, reinterpret_cast<const void*>(offsetof(Vertex, p)));
    gl.glEnableVertexAttribArray(1);
    gl.glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, vstride, reinterpret_cast<const void*>(offsetof(Vertex, n)));
    gl.glEnableVertexAttribArray(2);
    gl.glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, vstride, reinterpret_cast<const void*>(offsetof(Vertex, c)));
    gl.glGenBuffers(1, &g.ebo);
    gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
    gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)),
                    m.indices.data(), GL_STATIC_DRAW);
    // Per-instance attributes from the shared instance buffer (BaseInstance selects each mesh's range).
    gl.glBindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    const auto istride = static_cast<GLsizei>(sizeof(Instance));
    struct Attr {
      GLuint loc;
      GLint size;
      std::size_t offset;
    };
    const Attr attrs[] = {{3, 4, offsetof(Instance, r)},
                          {4, 4, offsetof(Instance, r) + 4 * sizeof(float)},
                          {5, 4, offsetof(Instance, r) + 8 * sizeof(float)},
                          {6, 3, offsetof(Instance, n)},
                          {7, 3, offsetof(Instance, n) + 3 * sizeof(float)},
                          {8, 3, offsetof(Instance, n) + 6 * sizeof(float)},
                          {9, 4, offsetof(Instance, color)},
                          {10, 1, offsetof(Instance, grid)}};
    for (const Attr& a : attrs) {
      gl.glEnableVertexAttribArray(a.loc);
      gl.glVertexAttribPointer(a.loc, a.size, GL_FLOAT, GL_FALSE, istride, reinterpret_cast<const void*>(a.offset));
      gl.glVertexAttribDivisor(a.loc, 1);
    }
    gl.glBindVertexArray(0);
    g.index_count = static_cast<GLsizei>(m.indices.size());
    return g;
  }

  const GpuMesh& mesh_for(const Geometry& g, int cylinder_segments) {
    std::string key;
    switch (g.type) {
      case GeometryType::kBox: key = "#box"; break;
      case GeometryType::kCylinder: key = "#cylinder"; break;
      case GeometryType::kSphere: key = "#sphere"; break;
      case GeometryType::kPlane: key = "#plane"; break;
      case GeometryType::kMesh: key = g.mesh_path; break;
    }
    if (auto it = meshes.find(key); it != meshes.end()) return it->second;
    CpuMesh m;
    switch (g.type) {
      case GeometryType::kBox: m = unit_box(); break;
      case GeometryType::kCylinder: m = unit_cylinder(cylinder_segments); break;
      case GeometryType::kSphere: m = unit_sphere(16, 32); break;
      case GeometryType::kPlane: m = unit_plane(); break;
      case GeometryType::kMesh: m = from_triangle_mesh(*load_mesh(g.mesh_path)); break;  // InputError when bad
    }
    return meshes.emplace(key, upload(m)).first->second;
  }
};

namespace {

// The linear part that maps the unit mesh to the geometry's size, in the geometry frame.
Eigen::Matrix3d geometry_scale(const Geometry& g) {
  switch (g.type) {
    case GeometryType::kBox: return g.box_size.asDiagonal();
    case GeometryType::kCylinder: return Eigen::Vector3d(g.radius, g.radius, g.length).asDiagonal();
    case GeometryType::kSphere: return Eigen::Matrix3d::Identity() * g.radius;
    case GeometryType::kPlane: {
      const Eigen::Vector3d n = g.plane_normal.norm() > 0 ? g.plane_normal.normalized() : Eigen::Vector3d::UnitZ();
      const Eigen::Matrix3d R = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
      return R * Eigen::Vector3d(g.plane_size.x(), g.plane_size.y(), 1.0).asDiagonal();
    }
    case GeometryType::kMesh: return g.mesh_scale.asDiagonal();
  }
  return Eigen::Matrix3d::Identity();
}

Instance make_instance(const Eigen::Isometry3d& X_WG, const Eigen::Matrix3d& S, const Rgba& color, bool grid) {
  Instance in{};
  const Eigen::Matrix3d L = X_WG.linear() * S;
  const Eigen::Vector3d t = X_WG.translation();
  Eigen::Matrix3d N = L.inverse().transpose();
  if (!N.allFinite()) N = X_WG.linear();  // degenerate (zero) scale: the shape is invisible anyway
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      in.r[4 * r + c] = static_cast<float>(L(r, c));
      in.n[3 * r + c] = static_cast<float>(N(r, c));
    }
    in.r[4 * r + 3] = static_cast<float>(t[r]);
  }
  for (int k = 0; k < 4; ++k) in.color[k] = color[static_cast<std::size_t>(k)];
  in.grid = grid ? 1.0f : 0.0f;
  return in;
}

}  // namespace

std::string osmesa_library() {
  const char* env = std::getenv("FUSELAB_OSMESA_LIBRARY");
  return env && *env ? std::string(env) : std::string(FUSELAB_OSMESA_LIBRARY);
}

void load_osmesa() { osmesa(); }

void check_osmesa_library(const std::string& library) {
  const OsMesaApi api = open_osmesa(library);
  dlclose(api.handle);  // a probe: the process's own OSMesa (osmesa()) keeps its own reference
}

Renderer::Renderer(const RenderOptions& options) : options_(options), impl_(std::make_unique<Impl>()) {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->api = &osmesa();  // loads libOSMesa at the first Renderer; RunError naming it when it cannot
  impl_->ctx = impl_->api->create_context_attribs(attribs, nullptr);
  if (!impl_->ctx) throw RunError("OSMesa: cannot create a GL 3.3 core context");
  try {
    impl_->make_current(16, 16);
    impl_->gl.load(*impl_->api);
    impl_->build_program();
    impl_->gl.glGenBuffers(1, &impl_->instance_vbo);
    warm_up();
  } catch (...) {
    impl_->api->destroy_context(impl_->ctx);
    throw;
  }
}

void Renderer::warm_up() {
  // llvmpipe compiles a shader's machine code at its first draw (5-40 ms), not at glLinkProgram: draw
  // every primitive mesh once into a tiny image now, so that a run's first camera frame costs what
  // the others do. Leaves no state behind that a render depends on (render_into sets all of it).
  std::vector<SceneItem> items(4);  // the plane first: it is then drawn last with GL_LEQUAL, a shader variant too
  items[0].geometry.type = GeometryType::kPlane;
  items[1].geometry.type = GeometryType::kBox;
  items[2].geometry.type = GeometryType::kCylinder;
  items[3].geometry.type = GeometryType::kSphere;
  items[0].geometry.plane_size = {4.0, 4.0};
  for (std::size_t i = 0; i < items.size(); ++i) items[i].X_WG.translation() << 3.0, 0.5 * static_cast<double>(i) - 0.75, 0.0;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation().z() = 0.5;
  Image scratch;
  render_into(items, CameraView::perspective(X_WC, 1.0, 16, 16), scratch);
}

Renderer::~Renderer() {
  if (!impl_ || !impl_->ctx) return;
  const OsMesaApi& api = *impl_->api;
  if (api.get_current_context() == impl_->ctx) api.make_current(nullptr, nullptr, 0, 0, 0);
  api.destroy_context(impl_->ctx);  // frees the context's buffers, arrays and program
}

std::string Renderer::gl_info() const {
  impl_->make_current(impl_->buf_w, impl_->buf_h);
  const auto* r = reinterpret_cast<const char*>(impl_->gl.glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(impl_->gl.glGetString(GL_VERSION));
  return std::string(r ? r : "?") + " / " + (v ? v : "?");
}

int Renderer::uploaded_mesh_count() const { return static_cast<int>(impl_->meshes.size()); }

Image Renderer::render(const std::vector<SceneItem>& scene, const CameraView& view, Shading shading) {
  Image out;
  render_into(scene, view, out, shading);
  return out;
}

void Renderer::render_into(const std::vector<SceneItem>& scene, const CameraView& view, Image& out, Shading shading) {
  view.validate("camera");
  Impl& im = *impl_;
  im.make_current(view.width, view.height);
  const GlFunctions& gl = im.gl;
  const bool flat = shading == Shading::kFlat;
  if (flat) im.build_flat_program();

  // View and projection. GL's eye frame looks down −z with y up; camera frame C has x forward,
  // y left, z up, so GL x = −C_y, GL y = C_z, GL z = −C_x.
  Eigen::Matrix4f view_proj;
  Eigen::Vector3f eye_W, view_dir_W;
  const bool ortho = view.projection == CameraView::Projection::kOrthographic;
  if (ortho) {
    Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
    const double l = view.x_min_m, r = view.x_max_m, b = view.y_min_m, t = view.y_max_m;
    const double n = 0.0, f = view.z_top_m - view.z_bottom_m;
    P(0, 0) = 2.0 / (r - l);
    P(0, 3) = -(r + l) / (r - l);
    P(1, 1) = 2.0 / (t - b);
    P(1, 3) = -(t + b) / (t - b);
    P(2, 2) = -2.0 / (f - n);
    P(2, 3) = -(f + n) / (f - n);
    P(3, 3) = 1.0;
    Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
    V(2, 3) = -view.z_top_m;
    view_proj = (P * V).cast<float>();
    eye_W = Eigen::Vector3f(static_cast<float>(0.5 * (l + r)), static_cast<float>(0.5 * (b + t)),
                            static_cast<float>(view.z_top_m));
    view_dir_W = Eigen::Vector3f(0, 0, -1);
  } else {
    Eigen::Matrix3d R_C_GL;
    R_C_GL << 0, 0, -1, -1, 0, 0, 0, 1, 0;
    Eigen::Isometry3d X_W_GL = view.X_WC;
    X_W_GL.linear() = view.X_WC.linear() * R_C_GL;
    const Eigen::Matrix4d V = X_W_GL.inverse().matrix();
    const Eigen::Matrix4f P = perspective_matrix(view.hfov_rad, static_cast<double>(view.width) / view.height,
                                                 view.near_m, view.far_m);
    view_proj = P * V.cast<float>();
    eye_W = view.X_WC.translation().cast<float>();
    view_dir_W = view.X_WC.linear().col(0).cast<float>();
  }

  // Instances grouped by mesh, in scene order (so that equal depths resolve the same way every time).
  std::vector<std::pair<const GpuMesh*, std::vector<Instance>>> groups;
  bool first_group_plane_in_range = false;  // see the draw order below
  auto add = [&](const Geometry& g, const Eigen::Isometry3d& X_WG, const Rgba& color, bool grid) {
    const GpuMesh* m = &im.mesh_for(g, options_.cylinder_segments);
    const Eigen::Matrix3d S = geometry_scale(g);
    const Instance in = make_instance(X_WG, S, color, grid);
    if (groups.empty() && g.type == GeometryType::kPlane) {
      // every corner of the plane nearer than 0.99 of the far distance (the depth is linear over it)
      const double far_m = ortho ? view.z_top_m - view.z_bottom_m : view.far_m;
      first_group_plane_in_range = true;
      for (const double u : {-0.5, 0.5})
        for (const double v : {-0.5, 0.5}) {
          const Eigen::Vector3d p_W = X_WG * (S * Eigen::Vector3d(u, v, 0.0));
          const double depth_m = ortho ? view.z_top_m - p_W.z() : (p_W - view.X_WC.translation()).dot(view.X_WC.linear().col(0));
          if (!(depth_m < 0.99 * far_m)) first_group_plane_in_range = false;
        }
    }
    for (auto& grp : groups)
      if (grp.first == m) {
        grp.second.push_back(in);
        return;
      }
    groups.push_back({m, {in}});
  };
  bool any_plane = false;
  for (const SceneItem& item : scene) {
    const Geometry& g = item.geometry;
    if (g.type == GeometryType::kPlane) any_plane = true;
    const bool banded = item.fiducial_id >= 0 && (g.type == GeometryType::kCylinder || g.type == GeometryType::kBox);
    if (!banded) {
      add(g, item.X_WG, item.color, g.type == GeometryType::kPlane && options_.floor_grid);
      continue;
    }
    // Three bands along the geometry's z, top band first.
    const std::array<int, 3> bands = fiducial_bands(item.fiducial_id);
    const double h = g.type == GeometryType::kCylinder ? g.length : g.box_size.z();
    Geometry band = g;
    if (g.type == GeometryType::kCylinder)
      band.length = h / 3.0;
    else
      band.box_size.z() = h / 3.0;
    for (int k = 0; k < 3; ++k) {
      Eigen::Isometry3d X_GB = Eigen::Isometry3d::Identity();
      X_GB.translation().z() = h / 3.0 * (1 - k);
      add(band, item.X_WG * X_GB, band_color(bands[static_cast<std::size_t>(k)]), false);
    }
  }
  if (!any_plane && options_.default_floor) {
    Geometry floor;
    floor.type = GeometryType::kPlane;
    floor.plane_size = {400.0, 400.0};
    Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
    // Centred under the camera, snapped to the grid so that lines stay put.
    const double s = options_.grid_spacing_m > 0 ? options_.grid_spacing_m : 1.0;
    X_WF.translation() << std::round(eye_W.x() / s) * s, std::round(eye_W.y() / s) * s, 0.0;
    add(floor, X_WF, options_.floor_color, options_.floor_grid);
  }

  im.instances.clear();
  std::vector<GLuint> first(groups.size());
  for (std::size_t i = 0; i < groups.size(); ++i) {
    first[i] = static_cast<GLuint>(im.instances.size());
    im.instances.insert(im.instances.end(), groups[i].second.begin(), groups[i].second.end());
  }
  gl.glBindBuffer(GL_ARRAY_BUFFER, im.instance_vbo);
  gl.glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(im.instances.size() * sizeof(Instance)),
                  im.instances.empty() ? nullptr : im.instances.data(), GL_STREAM_DRAW);

  gl.glViewport(0, 0, view.width, view.height);
  gl.glClearColor(options_.background[0], options_.background[1], options_.background[2], 1.0f);
  gl.glClearDepth(1.0);
  gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl.glEnable(GL_DEPTH_TEST);
  gl.glDepthFunc(GL_LESS);
  gl.glDisable(GL_CULL_FACE);
  const float grid_spacing = static_cast<float>(options_.grid_spacing_m > 0 ? options_.grid_spacing_m : 1.0);
  if (flat) {
    gl.glUseProgram(im.flat_program);
    gl.glUniformMatrix4fv(im.flat_u_view_proj, 1, GL_FALSE, view_proj.data());
    gl.glUniform1f(im.flat_u_grid, grid_spacing);
  } else {
    gl.glUseProgram(im.program);
    gl.glUniformMatrix4fv(im.u_view_proj, 1, GL_FALSE, view_proj.data());  // Eigen is column-major, as GL
    gl.glUniform3fv(im.u_eye, 1, eye_W.data());
    gl.glUniform3fv(im.u_view_dir, 1, view_dir_W.data());
    const Eigen::Vector3f light = options_.light_dir_W.normalized().cast<float>();
    gl.glUniform3fv(im.u_light, 1, light.data());
    gl.glUniform1i(im.u_ortho, ortho ? 1 : 0);
    gl.glUniform1f(im.u_grid, grid_spacing);
  }
  // Draw order. With GL_LESS the nearest fragment wins and, at equal depth, the one drawn first. A
  // ground plane drawn first is shaded everywhere and then mostly covered (walls, obstacles): when the
  // first group is one plane, draw it last with GL_LEQUAL instead, so that it is shaded only where it
  // is seen. Same pixels: the plane still wins exactly where it is nearest or ties (as the first drawn
  // did), and the rest resolve among themselves in their own order. The one case where LEQUAL differs
  // from LESS, a plane fragment at depth 1.0 (the far plane) over an empty pixel, cannot happen: every
  // corner of the plane is nearer than 0.99 of the far distance (else the plane stays first).
  const bool plane_last = first_group_plane_in_range && groups.size() > 1 && groups.front().second.size() == 1;
  auto draw = [&](std::size_t i) {
    gl.glBindVertexArray(groups[i].first->vao);
    gl.glDrawElementsInstancedBaseInstance(GL_TRIANGLES, groups[i].first->index_count, GL_UNSIGNED_INT, nullptr,
                                           static_cast<GLsizei>(groups[i].second.size()), first[i]);
  };
  for (std::size_t i = plane_last ? 1 : 0; i < groups.size(); ++i) draw(i);
  if (plane_last) {
    gl.glDepthFunc(GL_LEQUAL);
    draw(0);
  }
  gl.glBindVertexArray(0);
  gl.glFinish();

  // OSMesa's rows are bottom-up (docs/toolchain.md, trap 8): flip while dropping alpha.
  out.width = view.width;
  out.height = view.height;
  out.rgb.resize(3 * static_cast<std::size_t>(view.width) * view.height);
  for (int y = 0; y < view.height; ++y) {
    const std::uint8_t* src = im.buffer.data() + 4 * static_cast<std::size_t>(view.height - 1 - y) * view.width;
    std::uint8_t* dst = out.at(0, y);
    for (int x = 0; x < view.width; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
}

}  // namespace fuselab
