#pragma once
/// \file Offscreen OpenGL rendering with OSMesa (llvmpipe, no display needed).
///
/// libOSMesa is not linked: the first Renderer loads it with dlopen (osmesa_library()), so a process
/// that never renders never maps it (nor the libLLVM it pulls in, ~40 MB of resident memory).
/// llvmpipe then rasterizes on the calling thread (LP_NUM_THREADS=0, set when the environment does
/// not set it): a camera frame now and then in a run is cheaper without waking its worker threads;
/// set LP_NUM_THREADS (e.g. to the core count) before the first Renderer for long bursts of frames.
///
/// A Renderer owns one OSMesa core-profile context and its meshes (unit box, cylinder, sphere and plane,
/// and every mesh file it has drawn, uploaded once). Contexts are per thread: give each worker thread
/// its own Renderer and use a Renderer from one thread at a time (render() makes its context current
/// on the calling thread). One render is one instanced draw call per distinct mesh: object colours
/// travel as per-instance vertex attributes, never as per-draw uniforms (docs/toolchain.md, trap 9).
#include <memory>
#include <string>
#include <vector>

#include "render/camera_view.h"
#include "render/image.h"
#include "render/scene.h"

namespace fuselab {

/// How scenes look.
struct RenderOptions {
  Rgba background{0.78f, 0.84f, 0.92f, 1.0f};  ///< clear colour (sky)
  bool floor_grid = true;                      ///< draw grid lines on planes (and the default floor)
  double grid_spacing_m = 1.0;                 ///< grid line spacing (unit: m)
  bool default_floor = true;                   ///< draw a floor at z = 0 when the scene has no plane
  Rgba floor_color{0.80f, 0.80f, 0.78f, 1.0f};  ///< colour of that default floor
  Eigen::Vector3d light_dir_W{0.3, 0.2, 1.0};  ///< direction towards the sun-like light (normalised inside)
  int cylinder_segments = 32;                  ///< facets around a cylinder
};

/// How surfaces are coloured. kLit: a sun-like light (RenderOptions::light_dir_W), a head light and a
/// little specular, the camera's frames. kFlat: every surface in its own colour (the item's colour
/// times the mesh's), no light, so that a pixel shows that colour to 8-bit rounding: the overhead
/// snapshots, where everything seen faces up anyway. The floor grid is drawn in both.
enum class Shading { kLit, kFlat };

/// The OSMesa library the first Renderer loads: $FUSELAB_OSMESA_LIBRARY when set and not empty, else
/// the library CMake found at configure time (its soname, e.g. "libOSMesa.so.8").
std::string osmesa_library();

/// Loads `library` as OSMesa the way a Renderer does (dlopen, then every OSMesa function the renderer
/// needs) and unloads it again. Throws RunError naming the library, and the missing function if any,
/// when it cannot.
void check_osmesa_library(const std::string& library);

/// Loads the process's OSMesa now (what the first Renderer does first: dlopen of osmesa_library(),
/// ~50 ms with the libLLVM it pulls in), without making a context. Starts no thread, so it is safe
/// before fork(). Throws RunError as the Renderer does when the library cannot be loaded.
void load_osmesa();

class Renderer {
 public:
  /// Creates the OSMesa context (GL 3.3 core asked; llvmpipe gives 4.5), loading libOSMesa first if no
  /// Renderer has yet, and draws each primitive once into a 16×16 image so that llvmpipe compiles its
  /// shader code now rather than in the first frame (~1.3 ms + ~10 ms; the first Renderer of a process
  /// also pays ~70 ms of library loading). Throws RunError naming the library when it cannot be
  /// loaded, and when OSMesa cannot create a context or compile the shaders.
  explicit Renderer(const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `scene` as seen by `view`: RGB8, rows top-down. Throws InputError for an invalid view
  /// (CameraView::validate) and for a mesh file that is missing or unreadable (world/mesh.h).
  Image render(const std::vector<SceneItem>& scene, const CameraView& view, Shading shading = Shading::kLit);
  /// The same into `out` (reusing its storage).
  void render_into(const std::vector<SceneItem>& scene, const CameraView& view, Image& out, Shading shading = Shading::kLit);

  /// GL_RENDERER and GL_VERSION of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa 22.3.6".
  std::string gl_info() const;
  const RenderOptions& options() const { return options_; }
  /// Number of distinct meshes uploaded so far (primitives included).
  int uploaded_mesh_count() const;

 private:
  void warm_up();  // draws each primitive once, so that llvmpipe compiles its shaders at construction
  struct Impl;
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fuselab
