#include "shadecheck/webgl_backend.h"

#include <algorithm>
#include <cstring>
#include <regex>

#include "chromium.h"

namespace shadecheck::browser_text {
extern const char* const kWebglRemoteJs;
}

namespace shadecheck {

namespace {

using detail::base64_decode;
using detail::base64_encode;
using detail::Chromium;
using detail::Clock;
using detail::json;

// The page's end of the exchange, over the protocol: batches of calls, evaluated in order
class Remote {
 public:
  Remote(const std::string& program, const BackendOptions& o) : timeout_(o.browser_timeout_seconds) {
    BrowserOptions bo;
    bo.gl = o.browser_gl;
    browser_ = std::make_unique<Chromium>(program, bo, false);
    const json version = call("Browser.getVersion", json::object(), false);
    product_ = version.value("product", std::string());
    const json target = call("Target.createTarget", {{"url", "about:blank"}}, false);
    const json attached =
        call("Target.attachToTarget", {{"targetId", target.value("targetId", std::string())}, {"flatten", true}}, false);
    session_ = attached.value("sessionId", std::string());
    const json made = evaluate(browser_text::kWebglRemoteJs);
    if (!made.is_object() || made.contains("error"))
      throw EnvironmentError(fmt::format("{} ({}): {}", product_, o.browser_gl,
                                         made.is_object() ? made.value("error", std::string()) : "the page did not start"));
    vendor_ = made.value("vendor", std::string());
    renderer_ = made.value("renderer", std::string());
    version_ = made.value("version", std::string());
    glsl_ = made.value("glsl", std::string());
    float_targets_ = made.value("floatTargets", false);
  }

  // A call whose result nobody waits for: kept until the next call that returns something
  void push(json c) {
    batch_.push_back(std::move(c));
    if (batch_.size() >= 2048) flush();
  }
  // A call that returns: the batch so far, then this call, in one exchange
  json query(json c) {
    batch_.push_back(std::move(c));
    return flush();
  }
  json flush() {
    if (batch_.empty()) return nullptr;
    std::string expr = "window.__shadecheck_gl(";
    expr += batch_.dump(-1, ' ', false, json::error_handler_t::replace);
    expr += ")";
    batch_ = json::array();
    return evaluate(expr);
  }
  GLuint name() { return next_name_++; }

  [[nodiscard]] const std::string& product() const { return product_; }
  [[nodiscard]] bool float_targets() const { return float_targets_; }
  const GLubyte* string(GLenum e) const {
    const std::string* s = e == GL_VENDOR ? &vendor_ : e == GL_RENDERER ? &renderer_ : e == GL_VERSION ? &version_
                           : e == GL_SHADING_LANGUAGE_VERSION ? &glsl_ : &empty_;
    return reinterpret_cast<const GLubyte*>(s->c_str());
  }

 private:
  json call(const std::string& method, json params, bool on_page) {
    const int id = ++next_id_;
    json msg = {{"id", id}, {"method", method}, {"params", std::move(params)}};
    if (on_page) msg["sessionId"] = session_;
    browser_->send(msg);
    const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout_ * 1000.0));
    for (;;) {
      std::optional<json> m = browser_->receive(deadline);
      if (!m) throw EnvironmentError(fmt::format("the browser did not answer {} within {:g} s", method, timeout_));
      if (m->is_object() && m->contains("id") && (*m)["id"] == id) {
        if (m->contains("error"))
          throw EnvironmentError(fmt::format("the browser refused {}: {}", method,
                                             (*m)["error"].value("message", std::string("no reason given"))));
        return m->value("result", json::object());
      }
      // events (the target's) are not needed
    }
  }
  json evaluate(const std::string& expression) {
    const json r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, true);
    if (r.contains("exceptionDetails")) {
      const json& d = r["exceptionDetails"];
      std::string text = d.value("text", std::string("an exception"));
      if (d.contains("exception") && d["exception"].is_object())
        text = d["exception"].value("description", text).substr(0, 400);
      throw EnvironmentError("the browser's WebGL calls failed: " + text);
    }
    return r.contains("result") ? r["result"].value("value", json()) : json();
  }

  std::unique_ptr<Chromium> browser_;
  double timeout_;
  std::string session_, product_, vendor_, renderer_, version_, glsl_, empty_;
  bool float_targets_ = false;
  json batch_ = json::array();
  GLuint next_name_ = 1;
  int next_id_ = 0;
};

Remote* g_remote = nullptr;  // the context current in this process
Remote& R() { return *g_remote; }

std::string blob(const void* p, std::size_t n) {
  return p ? base64_encode(std::string(static_cast<const char*>(p), n)) : std::string();
}
json blob_or_null(const void* p, std::size_t n) { return p ? json(blob(p, n)) : json(nullptr); }
std::intptr_t offset_of(const void* p) { return reinterpret_cast<std::intptr_t>(p); }
GLint integer(const json& v) { return v.is_number() ? v.get<GLint>() : v.is_boolean() ? (v.get<bool>() ? 1 : 0) : 0; }
void copy_string(const std::string& s, GLsizei buf, GLsizei* len, GLchar* out) {
  const std::size_t n = buf > 0 ? std::min(s.size(), static_cast<std::size_t>(buf) - 1) : 0;
  if (out && buf > 0) {
    std::memcpy(out, s.data(), n);
    out[n] = '\0';
  }
  if (len) *len = static_cast<GLsizei>(n);
}
void copy_ints(const json& v, GLint* out, std::size_t most) {
  if (!out) return;
  if (!v.is_array()) {
    out[0] = integer(v);
    return;
  }
  for (std::size_t i = 0; i < v.size() && i < most; ++i) out[i] = integer(v[i]);
}
std::size_t per_pixel(GLenum format, GLenum type) {
  const std::size_t channels = format == GL_RGBA ? 4 : format == GL_RGB ? 3 : format == GL_RG ? 2 : 1;
  return channels * (type == GL_UNSIGNED_BYTE ? 1 : 4);
}
void gen(const char* kind, GLsizei n, GLuint* names) {
  for (GLsizei i = 0; i < n; ++i) {
    names[i] = R().name();
    R().push({"gen", kind, names[i]});
  }
}
void del(const char* kind, GLsizei n, const GLuint* names) {
  for (GLsizei i = 0; i < n; ++i)
    if (names[i]) R().push({"del", kind, names[i]});
}

// ---- the table's entries, GL's signatures ----
const GLubyte* GetString(GLenum e) { return R().string(e); }
const GLubyte* GetStringi(GLenum, GLuint) { return R().string(0); }
void GetIntegerv(GLenum p, GLint* out) { copy_ints(R().query({"getParameter", p}), out, 4); }
GLenum GetError() { return static_cast<GLenum>(integer(R().query({"getError"}))); }
void Viewport(GLint x, GLint y, GLsizei w, GLsizei h) { R().push({"viewport", x, y, w, h}); }
void ClearColor(GLfloat r, GLfloat g, GLfloat b, GLfloat a) { R().push({"clearColor", r, g, b, a}); }
void ClearDepthf(GLfloat d) { R().push({"clearDepth", d}); }
void Clear(GLbitfield mask) { R().push({"clear", mask}); }
void Enable(GLenum cap) { R().push({"enable", cap}); }
void Disable(GLenum cap) { R().push({"disable", cap}); }
void DepthFunc(GLenum f) { R().push({"depthFunc", f}); }
void CullFace(GLenum m) { R().push({"cullFace", m}); }
void FrontFace(GLenum m) { R().push({"frontFace", m}); }
void ReadPixels(GLint x, GLint y, GLsizei w, GLsizei h, GLenum format, GLenum type, void* out) {
  const json got = R().query({"readPixels", x, y, w, h, format, type});
  const std::vector<std::uint8_t> bytes = base64_decode(got.is_string() ? got.get<std::string>() : std::string());
  const std::size_t want = static_cast<std::size_t>(std::max(w, 0)) * static_cast<std::size_t>(std::max(h, 0)) *
                           per_pixel(format, type);
  if (bytes.size() != want)
    throw EnvironmentError(fmt::format("the browser sent {} bytes of pixels for {}x{}, not {}", bytes.size(), w, h, want));
  std::memcpy(out, bytes.data(), want);
}
void PixelStorei(GLenum p, GLint v) { R().push({"pixelStorei", p, v}); }
void Finish() { R().push({"finish"}); }
GLuint CreateShader(GLenum type) {
  const GLuint n = R().name();
  R().push({"createShader", n, type});
  return n;
}
void ShaderSource(GLuint sh, GLsizei count, const GLchar* const* strings, const GLint* lengths) {
  std::string text;
  for (GLsizei i = 0; i < count; ++i)
    text += lengths && lengths[i] >= 0 ? std::string(strings[i], static_cast<std::size_t>(lengths[i])) : std::string(strings[i]);
  R().push({"shaderSource", sh, text});
}
void CompileShader(GLuint sh) { R().push({"compileShader", sh}); }
void GetShaderiv(GLuint sh, GLenum p, GLint* out) { *out = integer(R().query({"getShaderiv", sh, p})); }
void GetShaderInfoLog(GLuint sh, GLsizei buf, GLsizei* len, GLchar* log) {
  const json s = R().query({"getShaderInfoLog", sh});
  copy_string(s.is_string() ? s.get<std::string>() : std::string(), buf, len, log);
}
void DeleteShader(GLuint sh) {
  if (sh) R().push({"del", "shader", sh});
}
GLuint CreateProgram() {
  const GLuint n = R().name();
  R().push({"createProgram", n});
  return n;
}
void AttachShader(GLuint p, GLuint sh) { R().push({"attachShader", p, sh}); }
void LinkProgram(GLuint p) { R().push({"linkProgram", p}); }
void GetProgramiv(GLuint p, GLenum pname, GLint* out) { *out = integer(R().query({"getProgramiv", p, pname})); }
void GetProgramInfoLog(GLuint p, GLsizei buf, GLsizei* len, GLchar* log) {
  const json s = R().query({"getProgramInfoLog", p});
  copy_string(s.is_string() ? s.get<std::string>() : std::string(), buf, len, log);
}
void DeleteProgram(GLuint p) {
  if (p) R().push({"del", "program", p});
}
void UseProgram(GLuint p) { R().push({"useProgram", p}); }
void active(GLuint p, GLuint index, bool attribute, GLsizei buf, GLsizei* len, GLint* size, GLenum* type, GLchar* name) {
  const json v = R().query({"getActive", p, index, attribute});
  copy_string(v.is_array() && !v.empty() && v[0].is_string() ? v[0].get<std::string>() : std::string(), buf, len, name);
  if (size) *size = v.is_array() && v.size() > 1 ? integer(v[1]) : 0;
  if (type) *type = static_cast<GLenum>(v.is_array() && v.size() > 2 ? integer(v[2]) : 0);
}
void GetActiveUniform(GLuint p, GLuint i, GLsizei buf, GLsizei* len, GLint* size, GLenum* type, GLchar* name) {
  active(p, i, false, buf, len, size, type, name);
}
void GetActiveAttrib(GLuint p, GLuint i, GLsizei buf, GLsizei* len, GLint* size, GLenum* type, GLchar* name) {
  active(p, i, true, buf, len, size, type, name);
}
GLint GetUniformLocation(GLuint p, const GLchar* name) { return integer(R().query({"getUniformLocation", p, name})); }
GLint GetAttribLocation(GLuint p, const GLchar* name) { return integer(R().query({"getAttribLocation", p, name})); }
void uniformfv(int n, GLint loc, GLsizei count, const GLfloat* v) {
  R().push({"uniformfv", n, loc, blob(v, static_cast<std::size_t>(count) * static_cast<std::size_t>(n) * sizeof(GLfloat))});
}
void Uniform1fv(GLint loc, GLsizei count, const GLfloat* v) { uniformfv(1, loc, count, v); }
void Uniform2fv(GLint loc, GLsizei count, const GLfloat* v) { uniformfv(2, loc, count, v); }
void Uniform3fv(GLint loc, GLsizei count, const GLfloat* v) { uniformfv(3, loc, count, v); }
void Uniform4fv(GLint loc, GLsizei count, const GLfloat* v) { uniformfv(4, loc, count, v); }
void Uniform1iv(GLint loc, GLsizei count, const GLint* v) {
  R().push({"uniform1iv", loc, blob(v, static_cast<std::size_t>(count) * sizeof(GLint))});
}
void UniformMatrix3fv(GLint loc, GLsizei count, GLboolean transpose, const GLfloat* v) {
  R().push({"uniformMatrixfv", 3, loc, transpose != 0, blob(v, static_cast<std::size_t>(count) * 9 * sizeof(GLfloat))});
}
void UniformMatrix4fv(GLint loc, GLsizei count, GLboolean transpose, const GLfloat* v) {
  R().push({"uniformMatrixfv", 4, loc, transpose != 0, blob(v, static_cast<std::size_t>(count) * 16 * sizeof(GLfloat))});
}
void GenBuffers(GLsizei n, GLuint* b) { gen("buffer", n, b); }
void BindBuffer(GLenum target, GLuint b) { R().push({"bindBuffer", target, b}); }
void BufferData(GLenum target, GLsizeiptr size, const void* data, GLenum usage) {
  R().push({"bufferData", target, size, blob_or_null(data, static_cast<std::size_t>(size)), usage});
}
void DeleteBuffers(GLsizei n, const GLuint* b) { del("buffer", n, b); }
void VertexAttribPointer(GLuint i, GLint size, GLenum type, GLboolean normalized, GLsizei stride, const void* p) {
  R().push({"vertexAttribPointer", i, size, type, normalized != 0, stride, offset_of(p)});
}
void EnableVertexAttribArray(GLuint i) { R().push({"enableVertexAttribArray", i}); }
void DisableVertexAttribArray(GLuint i) { R().push({"disableVertexAttribArray", i}); }
void VertexAttrib4f(GLuint i, GLfloat x, GLfloat y, GLfloat z, GLfloat w) { R().push({"vertexAttrib4f", i, x, y, z, w}); }
void GenFramebuffers(GLsizei n, GLuint* f) { gen("framebuffer", n, f); }
void BindFramebuffer(GLenum target, GLuint f) { R().push({"bindFramebuffer", target, f}); }
void FramebufferRenderbuffer(GLenum target, GLenum attachment, GLenum rb_target, GLuint rb) {
  R().push({"framebufferRenderbuffer", target, attachment, rb_target, rb});
}
GLenum CheckFramebufferStatus(GLenum target) {
  return static_cast<GLenum>(integer(R().query({"checkFramebufferStatus", target})));
}
void DeleteFramebuffers(GLsizei n, const GLuint* f) { del("framebuffer", n, f); }
void GenRenderbuffers(GLsizei n, GLuint* r) { gen("renderbuffer", n, r); }
void BindRenderbuffer(GLenum target, GLuint r) { R().push({"bindRenderbuffer", target, r}); }
void RenderbufferStorage(GLenum target, GLenum format, GLsizei w, GLsizei h) {
  R().push({"renderbufferStorage", target, format, w, h});
}
void DeleteRenderbuffers(GLsizei n, const GLuint* r) { del("renderbuffer", n, r); }
void DrawElements(GLenum mode, GLsizei count, GLenum type, const void* indices) {
  R().push({"drawElements", mode, count, type, offset_of(indices)});
}
void DrawArrays(GLenum mode, GLint first, GLsizei count) { R().push({"drawArrays", mode, first, count}); }
void GenTextures(GLsizei n, GLuint* t) { gen("texture", n, t); }
void BindTexture(GLenum target, GLuint t) { R().push({"bindTexture", target, t}); }
void TexImage2D(GLenum target, GLint level, GLint internal, GLsizei w, GLsizei h, GLint border, GLenum format, GLenum type,
                const void* pixels) {
  const std::size_t n = static_cast<std::size_t>(std::max(w, 0)) * static_cast<std::size_t>(std::max(h, 0)) *
                        per_pixel(format, type);
  R().push({"texImage2D", target, level, internal, w, h, border, format, type, blob_or_null(pixels, n)});
}
void TexParameteri(GLenum target, GLenum p, GLint v) { R().push({"texParameteri", target, p, v}); }
void ActiveTexture(GLenum unit) { R().push({"activeTexture", unit}); }
void DeleteTextures(GLsizei n, const GLuint* t) { del("texture", n, t); }
void GenVertexArrays(GLsizei n, GLuint* a) { gen("vertexArray", n, a); }
void BindVertexArray(GLuint a) { R().push({"bindVertexArray", a}); }
void DeleteVertexArrays(GLsizei n, const GLuint* a) { del("vertexArray", n, a); }
void GetActiveUniformsiv(GLuint p, GLsizei count, const GLuint* indices, GLenum pname, GLint* out) {
  json list = json::array();
  for (GLsizei i = 0; i < count; ++i) list.push_back(indices[i]);
  copy_ints(R().query({"getActiveUniformsiv", p, list, pname}), out, static_cast<std::size_t>(std::max(count, 0)));
}
void GetActiveUniformBlockiv(GLuint p, GLuint index, GLenum pname, GLint* out) {
  // GL_UNIFORM_BLOCK_ACTIVE_UNIFORM_INDICES fills as many as the block has; the renderer asks
  // only for single values
  copy_ints(R().query({"getActiveUniformBlockiv", p, index, pname}), out, 1);
}
void UniformBlockBinding(GLuint p, GLuint index, GLuint binding) { R().push({"uniformBlockBinding", p, index, binding}); }
void BindBufferBase(GLenum target, GLuint index, GLuint b) { R().push({"bindBufferBase", target, index, b}); }

gl::Api remote_api() {
  gl::Api a;
#define SHADECHECK_REMOTE_ENTRY(name) a.name = &name;
  SHADECHECK_GL_FUNCTIONS(SHADECHECK_REMOTE_ENTRY)
  SHADECHECK_GL_OPTIONAL(SHADECHECK_REMOTE_ENTRY)
#undef SHADECHECK_REMOTE_ENTRY
  return a;
}

class WebGlBackend final : public Backend {
 public:
  explicit WebGlBackend(const BackendOptions& o) {
    if (g_remote) throw EnvironmentError("one browser backend at a time in a process");
    if (o.browser_gl != "swiftshader" && o.browser_gl != "egl")
      throw EnvironmentError(fmt::format("--browser-gl {}: choose swiftshader or egl", o.browser_gl));
    remote_ = std::make_unique<Remote>(find_chromium(o.chromium), o);
    snap_ = o.browser_gl == "egl" ? 0.0 : kWebGlVertexSnapPx;
    g_remote = remote_.get();
    api_ = remote_api();
    info_ = query_driver(api_, "browser",
                         fmt::format("WebGL 2 ({}, ANGLE on {})", remote_->product(),
                                     o.browser_gl == "egl" ? "the machine's EGL" : "SwiftShader"));
    std::smatch m;
    if (std::regex_search(info_.renderer, m, std::regex(R"(Mesa ([0-9][0-9.]*[0-9]))"))) info_.mesa_version = m[1];
  }
  ~WebGlBackend() override {
    if (g_remote == remote_.get()) g_remote = nullptr;
  }
  WebGlBackend(const WebGlBackend&) = delete;
  WebGlBackend& operator=(const WebGlBackend&) = delete;
  [[nodiscard]] const gl::Api& api() const override { return api_; }
  [[nodiscard]] const DriverInfo& info() const override { return info_; }
  [[nodiscard]] bool is_es() const override { return true; }
  // SwiftShader snaps to GL ES's 4 sub-pixel bits and interpolates from there; through ANGLE on
  // Mesa's EGL, llvmpipe draws (8 bits, binary32 positions for attributes)
  [[nodiscard]] double vertex_snap_px() const override { return snap_; }
  // ANGLE marks mediump values RelaxedPrecision, and SwiftShader computes those (pow, exp2,
  // normalize...) with its faster, less precise routines
  [[nodiscard]] bool reduces_mediump() const override { return true; }

 private:
  std::unique_ptr<Remote> remote_;
  gl::Api api_;
  DriverInfo info_;
  double snap_ = kWebGlVertexSnapPx;
};

}  // namespace

std::unique_ptr<Backend> open_webgl(const BackendOptions& options) { return std::make_unique<WebGlBackend>(options); }

std::unique_ptr<Backend> open_any_backend(const std::string& name, const BackendOptions& options) {
  if (name == "browser") return open_webgl(options);
  if (name == "osmesa" || name == "egl") return open_backend(name, options);
  throw EnvironmentError("unknown backend '" + name + "' (choose osmesa, egl or browser)");
}

}  // namespace shadecheck
