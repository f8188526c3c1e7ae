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
};

std::unique_ptr<Backend> open_osmesa(const BackendOptions& options);
std::unique_ptr<Backend> open_egl(const BackendOptions& options);
std::unique_ptr<Backend> open_backend(const std::string& name, const BackendOptions& options);

// Fills vendor, renderer, versions from the current context.
DriverInfo query_driver(const gl::Api& api, std::string backend, std::string context);

}  // namespace shadecheck
