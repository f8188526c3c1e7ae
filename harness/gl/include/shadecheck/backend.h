// GL backends. A backend only makes a context current; everything drawn goes through the
// common renderer (renderer.h) over the backend's entry-point table, so the same code runs on
// OSMesa and EGL.
//
// Lifecycle:
//   1. open_backend(name, options): load the library at run time (dlopen), create a context of
//      the requested API, make it current. A missing library or a refused context throws
//      EnvironmentError naming what was tried.
//   2. api(): the GL entry points of that context; info(): what produced the results.
//   3. The renderer draws any number of cases in the context; the backend is destroyed last.
#pragma once

#include <memory>
#include <string>

#include "shadecheck/gl_api.h"

namespace shadecheck {

enum class ContextApi { gl_compat, gl_core, gles2, gles3 };

struct BackendOptions {
  ContextApi api = ContextApi::gl_compat;
  // Library path override (tests point it at a file that is not there).
  std::string library;
  // The browser backend (WebGL 2 in headless Chromium, harness/browser): the browser's program
  // (empty: chromium-headless-shell on PATH), what its WebGL draws with (swiftshader | egl), and
  // how long one exchange with it may take
  std::string chromium;
  std::string browser_gl = "swiftshader";
  double browser_timeout_seconds = 60.0;
};

struct DriverInfo {
  std::string backend;      // "osmesa" | "egl"
  std::string context;      // "OpenGL compatibility" | "OpenGL ES 3"
  std::string vendor;
  std::string renderer;     // "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version;      // GL_VERSION
  std::string glsl_version; // GL_SHADING_LANGUAGE_VERSION
  std::string mesa_version; // "22.3.6", from GL_VERSION where Mesa says so
};

class Backend {
 public:
  virtual ~Backend() = default;
  [[nodiscard]] virtual const gl::Api& api() const = 0;
  [[nodiscard]] virtual const DriverInfo& info() const = 0;
  [[nodiscard]] virtual bool is_es() const = 0;
  // A desktop core-profile context: legacy GLSL (no #version) is not accepted as it is.
  [[nodiscard]] virtual bool is_core() const { return false; }
  // How far (pixels, per window coordinate) this GL may move a vertex when it snaps it to its
  // sub-pixel grid, where it then rasterizes and interpolates from the snapped position: the
  // reference widens its edge margin and its interpolation bands by it. 0: the reference's own
  // assumptions (8 sub-pixel bits for coverage, binary32 positions for attributes: llvmpipe's).
  [[nodiscard]] virtual double vertex_snap_px() const { return 0.0; }
  // Computes what a shader declares mediump at mediump's precision (GLSL ES allows it; llvmpipe
  // computes everything in binary32, SwiftShader under ANGLE does not): such a shader is judged
  // within mediump's bands.
  [[nodiscard]] virtual bool reduces_mediump() const { return false; }
};

std::unique_ptr<Backend> open_osmesa(const BackendOptions& options);
std::unique_ptr<Backend> open_egl(const BackendOptions& options);
std::unique_ptr<Backend> open_backend(const std::string& name, const BackendOptions& options);

// Fills vendor, renderer, versions from the current context.
DriverInfo query_driver(const gl::Api& api, std::string backend, std::string context);

}  // namespace shadecheck
