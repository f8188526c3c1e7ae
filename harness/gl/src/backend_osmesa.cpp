// OSMesa: Mesa's off-screen context, opened at run time so that a machine without it can still
// use EGL, and says so clearly rather than failing to start.
#include <dlfcn.h>

#include <GL/osmesa.h>

#include <vector>

#include "shadecheck/backend.h"
#include "shadecheck/errors.h"

#ifndef SHADECHECK_OSMESA_SONAME
#define SHADECHECK_OSMESA_SONAME "libOSMesa.so.8"
#endif

namespace shadecheck {
namespace {

using CreateContextAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using GetProcAddressFn = OSMESAproc (*)(const char*);
using DestroyContextFn = void (*)(OSMesaContext);

class OsMesaBackend final : public Backend {
 public:
  explicit OsMesaBackend(const BackendOptions& opt) {
    const std::string lib = opt.library.empty() ? SHADECHECK_OSMESA_SONAME : opt.library;
    if (opt.api != ContextApi::gl_compat)
      throw EnvironmentError("osmesa: only desktop OpenGL contexts are available (use --backend egl for OpenGL ES)");
    handle_ = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_)
      throw EnvironmentError("osmesa: cannot load " + lib + " (" + dlerror() +
                             "); install libosmesa6, or use --backend egl");
    create_ = reinterpret_cast<CreateContextAttribsFn>(dlsym(handle_, "OSMesaCreateContextAttribs"));
    make_current_ = reinterpret_cast<MakeCurrentFn>(dlsym(handle_, "OSMesaMakeCurrent"));
    get_proc_ = reinterpret_cast<GetProcAddressFn>(dlsym(handle_, "OSMesaGetProcAddress"));
    destroy_ = reinterpret_cast<DestroyContextFn>(dlsym(handle_, "OSMesaDestroyContext"));
    if (!create_ || !make_current_ || !get_proc_ || !destroy_)
      throw EnvironmentError("osmesa: " + lib + " lacks the OSMesa entry points (OSMesaCreateContextAttribs)");
    const int attribs[] = {OSMESA_FORMAT,       OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                           OSMESA_STENCIL_BITS, 0,           OSMESA_PROFILE,    OSMESA_COMPAT_PROFILE,
                           0};
    ctx_ = create_(attribs, nullptr);
    if (!ctx_) throw EnvironmentError("osmesa: OSMesaCreateContextAttribs refused a compatibility-profile context");
    // The default framebuffer is unused (every case draws into its own framebuffer object),
    // but OSMesa needs one to make the context current.
    buffer_.assign(4 * 4, 0);
    if (!make_current_(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 2, 2))
      throw EnvironmentError("osmesa: OSMesaMakeCurrent failed");
    const std::string missing = gl::load(api_, &OsMesaBackend::load_proc, this);
    if (!missing.empty()) throw EnvironmentError("osmesa: the driver does not provide " + missing);
    info_ = query_driver(api_, "osmesa", "OpenGL compatibility profile");
  }

  ~OsMesaBackend() override {
    if (ctx_) destroy_(ctx_);
    // The library stays loaded: llvmpipe's threads may outlive the context briefly.
  }

  [[nodiscard]] const gl::Api& api() const override { return api_; }
  [[nodiscard]] const DriverInfo& info() const override { return info_; }
  [[nodiscard]] bool is_es() const override { return false; }

 private:
  static void* load_proc(const char* name, void* self) {
    return reinterpret_cast<void*>(static_cast<OsMesaBackend*>(self)->get_proc_(name));
  }

  void* handle_ = nullptr;
  CreateContextAttribsFn create_ = nullptr;
  MakeCurrentFn make_current_ = nullptr;
  GetProcAddressFn get_proc_ = nullptr;
  DestroyContextFn destroy_ = nullptr;
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
  gl::Api api_;
  DriverInfo info_;
};

}  // namespace

std::unique_ptr<Backend> open_osmesa(const BackendOptions& options) {
  return std::make_unique<OsMesaBackend>(options);
}

}  // namespace shadecheck
