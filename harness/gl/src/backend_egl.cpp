// EGL on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless): no window system, no
// device node; desktop GL compatibility contexts and GLES 2/3 contexts. Opened at run time.
#include <dlfcn.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <string>

#include "shadecheck/backend.h"
#include "shadecheck/errors.h"

#ifndef SHADECHECK_EGL_SONAME
#define SHADECHECK_EGL_SONAME "libEGL.so.1"
#endif

namespace shadecheck {
namespace {

class EglBackend final : public Backend {
 public:
  explicit EglBackend(const BackendOptions& opt)
      : es_(opt.api == ContextApi::gles2 || opt.api == ContextApi::gles3), core_(opt.api == ContextApi::gl_core) {
    const std::string lib = opt.library.empty() ? SHADECHECK_EGL_SONAME : opt.library;
    handle_ = dlopen(lib.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle_)
      throw EnvironmentError("egl: cannot load " + lib + " (" + dlerror() + "); install libegl1 and libegl-mesa0");
    get_proc_ = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(dlsym(handle_, "eglGetProcAddress"));
    if (!get_proc_) throw EnvironmentError("egl: " + lib + " lacks eglGetProcAddress");
    const auto fn = [&](const char* name) {
      void* p = reinterpret_cast<void*>(get_proc_(name));
      if (!p) p = dlsym(handle_, name);
      if (!p) throw EnvironmentError(std::string("egl: the EGL library lacks ") + name);
      return p;
    };
    auto query_string = reinterpret_cast<PFNEGLQUERYSTRINGPROC>(fn("eglQueryString"));
    const char* client_ext = query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client_ext || !std::strstr(client_ext, "EGL_MESA_platform_surfaceless"))
      throw EnvironmentError("egl: EGL_MESA_platform_surfaceless is not offered (is Mesa's libegl-mesa0 installed?)");
    auto get_platform_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(fn("eglGetPlatformDisplayEXT"));
    initialize_ = reinterpret_cast<PFNEGLINITIALIZEPROC>(fn("eglInitialize"));
    terminate_ = reinterpret_cast<PFNEGLTERMINATEPROC>(fn("eglTerminate"));
    auto bind_api = reinterpret_cast<PFNEGLBINDAPIPROC>(fn("eglBindAPI"));
    auto choose_config = reinterpret_cast<PFNEGLCHOOSECONFIGPROC>(fn("eglChooseConfig"));
    auto create_context = reinterpret_cast<PFNEGLCREATECONTEXTPROC>(fn("eglCreateContext"));
    destroy_context_ = reinterpret_cast<PFNEGLDESTROYCONTEXTPROC>(fn("eglDestroyContext"));
    make_current_ = reinterpret_cast<PFNEGLMAKECURRENTPROC>(fn("eglMakeCurrent"));
    auto get_error = reinterpret_cast<PFNEGLGETERRORPROC>(fn("eglGetError"));

    dpy_ = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy_ == EGL_NO_DISPLAY || !initialize_(dpy_, &major, &minor))
      throw EnvironmentError("egl: eglInitialize failed on the surfaceless platform (error 0x" +
                             hex(get_error()) + ")");
    const char* dpy_ext = query_string(dpy_, EGL_EXTENSIONS);
    if (!dpy_ext || !std::strstr(dpy_ext, "EGL_KHR_surfaceless_context"))
      throw EnvironmentError("egl: the display lacks EGL_KHR_surfaceless_context");
    if (!bind_api(es_ ? EGL_OPENGL_ES_API : EGL_OPENGL_API))
      throw EnvironmentError(std::string("egl: eglBindAPI(") + (es_ ? "EGL_OPENGL_ES_API" : "EGL_OPENGL_API") + ") failed");
    const EGLint renderable = !es_                             ? EGL_OPENGL_BIT
                              : opt.api == ContextApi::gles3   ? EGL_OPENGL_ES3_BIT
                                                               : EGL_OPENGL_ES2_BIT;
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, renderable,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!choose_config(dpy_, config_attribs, &config, 1, &n) || n == 0) config = nullptr;
    EGLint ctx_attribs[8];
    int k = 0;
    if (opt.api == ContextApi::gl_compat) {
      ctx_attribs[k++] = EGL_CONTEXT_OPENGL_PROFILE_MASK;
      ctx_attribs[k++] = EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT;
    } else if (core_) {
      ctx_attribs[k++] = EGL_CONTEXT_OPENGL_PROFILE_MASK;
      ctx_attribs[k++] = EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT;
      ctx_attribs[k++] = EGL_CONTEXT_MAJOR_VERSION;
      ctx_attribs[k++] = 3;
      ctx_attribs[k++] = EGL_CONTEXT_MINOR_VERSION;
      ctx_attribs[k++] = 3;
    } else {
      ctx_attribs[k++] = EGL_CONTEXT_MAJOR_VERSION;
      ctx_attribs[k++] = opt.api == ContextApi::gles3 ? 3 : 2;
    }
    ctx_attribs[k] = EGL_NONE;
    ctx_ = create_context(dpy_, config, EGL_NO_CONTEXT, ctx_attribs);
    if (ctx_ == EGL_NO_CONTEXT)
      throw EnvironmentError("egl: eglCreateContext refused a " + context_name(opt.api) +
                             " context (error 0x" + hex(get_error()) + ")");
    if (!make_current_(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_))
      throw EnvironmentError("egl: eglMakeCurrent without a surface failed (error 0x" + hex(get_error()) + ")");
    const std::string missing = gl::load(api_, &EglBackend::load_proc, this);
    if (!missing.empty()) throw EnvironmentError("egl: the driver does not provide " + missing);
    info_ = query_driver(api_, "egl", context_name(opt.api));
  }

  ~EglBackend() override {
    if (ctx_ != EGL_NO_CONTEXT) {
      make_current_(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      destroy_context_(dpy_, ctx_);
    }
    if (dpy_ != EGL_NO_DISPLAY) terminate_(dpy_);
  }

  [[nodiscard]] const gl::Api& api() const override { return api_; }
  [[nodiscard]] const DriverInfo& info() const override { return info_; }
  [[nodiscard]] bool is_es() const override { return es_; }
  [[nodiscard]] bool is_core() const override { return core_; }

 private:
  static std::string hex(EGLint v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%04X", static_cast<unsigned>(v));
    return buf;
  }
  static std::string context_name(ContextApi a) {
    switch (a) {
      case ContextApi::gl_compat: return "OpenGL compatibility profile";
      case ContextApi::gl_core: return "OpenGL core profile";
      case ContextApi::gles2: return "OpenGL ES 2";
      case ContextApi::gles3: return "OpenGL ES 3";
    }
    return "?";
  }
  static void* load_proc(const char* name, void* self) {
    auto* me = static_cast<EglBackend*>(self);
    void* p = reinterpret_cast<void*>(me->get_proc_(name));
    return p;
  }

  bool es_, core_;
  void* handle_ = nullptr;
  PFNEGLGETPROCADDRESSPROC get_proc_ = nullptr;
  PFNEGLINITIALIZEPROC initialize_ = nullptr;
  PFNEGLTERMINATEPROC terminate_ = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroy_context_ = nullptr;
  PFNEGLMAKECURRENTPROC make_current_ = nullptr;
  EGLDisplay dpy_ = EGL_NO_DISPLAY;
  EGLContext ctx_ = EGL_NO_CONTEXT;
  gl::Api api_;
  DriverInfo info_;
};

}  // namespace

std::unique_ptr<Backend> open_egl(const BackendOptions& options) {
  return std::make_unique<EglBackend>(options);
}

}  // namespace shadecheck
