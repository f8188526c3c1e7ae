#include "shadecheck/renderer.h"

#include "shadecheck/golden.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>

namespace shadecheck {

ShaderFile read_shader_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, 0, "no such shader file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in && !in.eof()) throw InputError(path, 0, "cannot read the shader");
  return ShaderFile(path, ss.str());
}

namespace {

using Clock = std::chrono::steady_clock;

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

std::string strip_array_suffix(std::string name) {
  if (name.size() > 3 && name.compare(name.size() - 3, 3, "[0]") == 0) name.resize(name.size() - 3);
  return name;
}

}  // namespace

int declaration_line(const std::string& text, const std::string& name, bool uniforms_only) {
  const auto word_at = [&](const std::string& line, const std::string& w) {
    for (std::size_t at = line.find(w); at != std::string::npos; at = line.find(w, at + 1)) {
      const auto id = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
      if ((at == 0 || !id(line[at - 1])) && (at + w.size() >= line.size() || !id(line[at + w.size()]))) return true;
    }
    return false;
  };
  int n = 0;
  bool in_block = false;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    ++n;
    start = end + 1;
    // Block and line comments out
    std::string code;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (in_block) {
        if (line.compare(i, 2, "*/") == 0) in_block = false, ++i;
        continue;
      }
      if (line.compare(i, 2, "/*") == 0) {
        in_block = true;
        ++i;
        continue;
      }
      if (line.compare(i, 2, "//") == 0) break;
      code += line[i];
    }
    const bool declares = word_at(code, "uniform") || (!uniforms_only && (word_at(code, "attribute") || word_at(code, "in")));
    if (declares && word_at(code, name)) return n;
    if (end == text.size()) break;
  }
  return 0;
}

std::string rewrite_info_log(const std::string& log, const std::string& path, const LineMap& lines) {
  // Mesa: "0:12(5): error: ..."; other drivers: "ERROR: 0:12: ..."
  static const std::regex mesa(R"((\d+):(\d+)\((\d+)\):)");
  static const std::regex other(R"(ERROR: (\d+):(\d+):)");
  std::string out;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, mesa)) {
      const int l = lines.to_file(std::stoi(m[2]));
      line = m.prefix().str() + path + ":" + std::to_string(l) + ":" + m[3].str() + ":" + m.suffix().str();
    } else if (std::regex_search(line, m, other)) {
      const int l = lines.to_file(std::stoi(m[2]));
      line = m.prefix().str() + path + ":" + std::to_string(l) + ": error:" + m.suffix().str();
    }
    out += line + "\n";
  }
  return out;
}

GlslVersion glsl_version_of(const std::string& source) {
  static const std::regex re(R"(^[ \t]*#[ \t]*version[ \t]+(\d+)[ \t]*(es)?)", std::regex::multiline);
  GlslVersion v;
  std::smatch m;
  if (std::regex_search(source, m, re)) {
    v.number = std::stoi(m[1]);
    v.es = m[2].matched || v.number == 100;
    v.declared = true;
  }
  return v;
}

Renderer::Renderer(Backend& backend) : backend_(backend), gl_(backend.api()) {
  if (gl_.GenVertexArrays) {
    gl_.GenVertexArrays(1, &vao_);
    gl_.BindVertexArray(vao_);
  }
}

Renderer::~Renderer() {
  for (auto& [key, p] : programs_) {
    gl_.DeleteProgram(p->id);
    gl_.DeleteProgram(p->coverage_id);
  }
  for (auto& [key, t] : targets_) {
    gl_.DeleteFramebuffers(1, &t.fbo);
    gl_.DeleteRenderbuffers(1, &t.color);
    gl_.DeleteRenderbuffers(1, &t.depth);
  }
  if (vao_) gl_.DeleteVertexArrays(1, &vao_);
  if (white_) gl_.DeleteTextures(1, &white_);
}

namespace {
// Legacy GLSL (no #version: 1.10, or ES 1.00 style) on a core-profile context: GLSL 3.30 with
// the old qualifiers and gl_FragColor spelt as macros, so the same text compiles.
std::string core_header(unsigned stage) {
  if (stage == GL_VERTEX_SHADER) return "#version 330 core\n#define attribute in\n#define varying out\n";
  return "#version 330 core\n#define varying in\nout vec4 shadecheck_FragColor;\n#define gl_FragColor shadecheck_FragColor\n";
}
}  // namespace

unsigned Renderer::compile(unsigned stage, const ShaderFile& given) {
  const ShaderFile file =
      backend_.is_core() && !glsl_version_of(given.text).declared ? with_defines(given, core_header(stage)) : given;
  const GLuint sh = gl_.CreateShader(stage);
  const char* src = file.text.c_str();
  const auto len = static_cast<GLint>(file.text.size());
  gl_.ShaderSource(sh, 1, &src, &len);
  gl_.CompileShader(sh);
  GLint ok = 0, log_len = 0;
  gl_.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  gl_.GetShaderiv(sh, GL_INFO_LOG_LENGTH, &log_len);
  std::string log(static_cast<std::size_t>(std::max(log_len, 1)), '\0');
  gl_.GetShaderInfoLog(sh, static_cast<GLsizei>(log.size()), nullptr, log.data());
  log.resize(std::strlen(log.c_str()));
  if (!ok) {
    gl_.DeleteShader(sh);
    const std::string rewritten = rewrite_info_log(log, file.path, file.lines);
    // The first error line, as the headline
    std::smatch m;
    int line = 0;
    std::string first = rewritten.substr(0, rewritten.find('\n'));
    // Mesa's "file:12:5: error: ...", ANGLE's (WebGL's) "file:12: error: ..."
    if (std::regex_search(rewritten, m, std::regex(":(\\d+)(:\\d+)?: (error: ?[^\n]*)"))) {
      line = std::stoi(m[1]);
      first = m[3];
    }
    throw ShaderError(ShaderError::Kind::compile,
                      {file.path, line, std::string(stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                                            " shader does not compile: " + first},
                      rewritten);
  }
  return sh;
}

unsigned Renderer::link(unsigned vs, unsigned fs, const std::string& vs_path, const std::string& fs_path) {
  const GLuint p = gl_.CreateProgram();
  gl_.AttachShader(p, vs);
  gl_.AttachShader(p, fs);
  gl_.LinkProgram(p);
  GLint ok = 0, log_len = 0;
  gl_.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    gl_.GetProgramiv(p, GL_INFO_LOG_LENGTH, &log_len);
    std::string log(static_cast<std::size_t>(std::max(log_len, 1)), '\0');
    gl_.GetProgramInfoLog(p, static_cast<GLsizei>(log.size()), nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    gl_.DeleteProgram(p);
    const std::string first = log.substr(0, log.find('\n'));
    throw ShaderError(ShaderError::Kind::link,
                      {vs_path, 0, "program (" + vs_path + " + " + fs_path + ") does not link: " + first}, log);
  }
  return p;
}

namespace {
std::vector<ActiveVar> active(const gl::Api& gl, GLuint p, bool attributes) {
  GLint count = 0;
  gl.GetProgramiv(p, attributes ? GL_ACTIVE_ATTRIBUTES : GL_ACTIVE_UNIFORMS, &count);
  std::vector<ActiveVar> out;
  for (GLint i = 0; i < count; ++i) {
    char name[256];
    GLsizei len = 0;
    GLint size = 0;
    GLenum type = 0;
    if (attributes) {
      gl.GetActiveAttrib(p, static_cast<GLuint>(i), sizeof name, &len, &size, &type, name);
    } else {
      gl.GetActiveUniform(p, static_cast<GLuint>(i), sizeof name, &len, &size, &type, name);
    }
    ActiveVar v;
    v.name = strip_array_suffix(std::string(name, static_cast<std::size_t>(len)));
    v.type = type;
    v.size = size;
    v.location = attributes ? gl.GetAttribLocation(p, name) : gl.GetUniformLocation(p, name);
    if (!attributes && gl.GetActiveUniformsiv) {
      // A member of a uniform block has no location: it is written at GL's offset in the block
      const GLuint index = static_cast<GLuint>(i);
      GLint block = -1, offset = 0, astride = 0, mstride = 0, row = 0;
      gl.GetActiveUniformsiv(p, 1, &index, GL_UNIFORM_BLOCK_INDEX, &block);
      if (block >= 0) {
        gl.GetActiveUniformsiv(p, 1, &index, GL_UNIFORM_OFFSET, &offset);
        gl.GetActiveUniformsiv(p, 1, &index, GL_UNIFORM_ARRAY_STRIDE, &astride);
        gl.GetActiveUniformsiv(p, 1, &index, GL_UNIFORM_MATRIX_STRIDE, &mstride);
        gl.GetActiveUniformsiv(p, 1, &index, GL_UNIFORM_IS_ROW_MAJOR, &row);
        v.block = block, v.offset = offset, v.array_stride = astride, v.matrix_stride = mstride, v.row_major = row != 0;
      }
    }
    if (v.name.rfind("gl_", 0) == 0) continue;  // built-ins
    out.push_back(v);
  }
  return out;
}

std::vector<UniformBlock> blocks_of(const gl::Api& gl, GLuint p) {
  std::vector<UniformBlock> out;
  if (!gl.GetActiveUniformBlockiv) return out;
  GLint count = 0;
  gl.GetProgramiv(p, GL_ACTIVE_UNIFORM_BLOCKS, &count);
  for (GLint i = 0; i < count; ++i) {
    UniformBlock b;
    b.index = i;
    gl.GetActiveUniformBlockiv(p, static_cast<GLuint>(i), GL_UNIFORM_BLOCK_DATA_SIZE, &b.size);
    out.push_back(b);
  }
  return out;
}

std::string coverage_fragment_source(const GlslVersion& v) {
  std::string head;
  if (v.declared) head = "#version " + std::to_string(v.number) + (v.es && v.number >= 300 ? " es" : "") + "\n";
  const bool modern = v.es ? v.number >= 300 : v.number >= 130;
  if (v.es) head += "precision mediump float;\n";
  if (modern) return head + "out vec4 shadecheck_coverage;\nvoid main() { shadecheck_coverage = vec4(1.0); }\n";
  return head + "void main() { gl_FragColor = vec4(1.0); }\n";
}
}  // namespace

const Program& Renderer::program(const ShaderFile& vertex, const ShaderFile& fragment) {
  const std::string key = vertex.text + '\0' + fragment.text;
  if (auto it = programs_.find(key); it != programs_.end()) return *it->second;
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    gl_.DeleteShader(vs);
    throw;
  }
  auto prog = std::make_unique<Program>();
  prog->vertex = vertex;
  prog->fragment = fragment;
  try {
    prog->id = link(vs, fs, vertex.path, fragment.path);
    const ShaderFile cov{"<shadecheck coverage shader>", coverage_fragment_source(glsl_version_of(vertex.text))};
    const GLuint cfs = compile(GL_FRAGMENT_SHADER, cov);
    prog->coverage_id = link(vs, cfs, vertex.path, cov.path);
    gl_.DeleteShader(cfs);
  } catch (...) {
    gl_.DeleteShader(vs);
    gl_.DeleteShader(fs);
    if (prog->id) gl_.DeleteProgram(prog->id);
    throw;
  }
  gl_.DeleteShader(vs);
  gl_.DeleteShader(fs);
  prog->attributes = active(gl_, prog->id, true);
  prog->uniforms = active(gl_, prog->id, false);
  prog->coverage_attributes = active(gl_, prog->coverage_id, true);
  prog->coverage_uniforms = active(gl_, prog->coverage_id, false);
  prog->blocks = blocks_of(gl_, prog->id);
  prog->coverage_blocks = blocks_of(gl_, prog->coverage_id);
  auto& slot = programs_[key];
  slot = std::move(prog);
  return *slot;
}

void Renderer::check_interface(const Program& prog, const Profile& profile, const ref::Scene& scene,
                               const std::string& case_file) const {
  const auto where = [&](const std::string& name, int& line) -> const std::string& {
    line = prog.vertex.lines.to_file(declaration_line(prog.vertex.text, name));
    if (line > 0) return prog.vertex.path;
    line = prog.fragment.lines.to_file(declaration_line(prog.fragment.text, name));
    return line > 0 ? prog.fragment.path : prog.vertex.path;
  };
  // Every name the profile does not know, in one error (the first as the headline)
  std::vector<Diagnostic> unknown;
  for (const bool attribute : {true, false})
    for (const ActiveVar& v : attribute ? prog.attributes : prog.uniforms) {
      const ProfileEntry* e = profile.find(v.name);
      if (e && e->attribute == attribute) continue;
      int line = 0;
      const std::string& file = where(v.name, line);
      unknown.push_back({file, line, std::string(attribute ? "attribute" : "uniform") + " '" + v.name + "' is not part of profile " +
                                         profile.name + " (nearest known names: " + join(profile.nearest(v.name, attribute)) + ")"});
    }
  if (!unknown.empty()) {
    std::string all;
    for (std::size_t k = 1; k < unknown.size(); ++k) all += "; and " + unknown[k].str();
    Diagnostic d = unknown[0];
    d.message += all;
    throw ShaderError(ShaderError::Kind::interface, d);
  }
  std::vector<std::string> names;
  for (const ActiveVar& u : prog.uniforms) names.push_back(u.name);
  const std::optional<LightsApart> apart =
      lights_apart(profile, names) ? std::optional<LightsApart>(split_lights(scene)) : std::nullopt;
  const auto check = [&](const ActiveVar& v, bool attribute) {
    int line = 0;
    const std::string& file = where(v.name, line);
    const char* kind = attribute ? "attribute" : "uniform";
    const ProfileEntry* e = profile.find(v.name);
    const bool type_ok = attribute ? (v.type == GL_FLOAT_VEC4 || v.type == GL_FLOAT_VEC3 ||
                                      (v.type == GL_FLOAT_VEC2 && e->quantity == Quantity::texcoord))
                                   : v.type == e->gl_type;
    if (!type_ok || (!attribute && v.size != 1 && !e->per_light)) {
      throw ShaderError(ShaderError::Kind::interface,
                        {file, line, std::string(kind) + " '" + v.name + "' is declared " + gl_type_name(v.type) +
                                         (v.size > 1 ? "[" + std::to_string(v.size) + "]" : "") + "; profile " +
                                         profile.name + " gives it as " + gl_type_name(e->gl_type) + " (" +
                                         e->meaning + ")"});
    }
    if (!attribute && e->quantity != Quantity::pinned) {
      const Supplied s = supply_entry(*e, scene, 0, apart ? &*apart : nullptr);
      if (!s.why_not.empty())
        throw InputError(case_file, 0,
                         "the case cannot supply uniform '" + v.name + "' (" + e->meaning + ") declared at " + file +
                             ":" + std::to_string(line) + ": " + s.why_not);
    }
  };
  for (const ActiveVar& v : prog.attributes) check(v, true);
  for (const ActiveVar& v : prog.uniforms) check(v, false);
}

const Renderer::Target_& Renderer::framebuffer(int w, int h, Target t) {
  const auto key = std::make_tuple(w, h, static_cast<int>(t));
  if (auto it = targets_.find(key); it != targets_.end()) return it->second;
  Target_ fb;
  gl_.GenFramebuffers(1, &fb.fbo);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
  gl_.GenRenderbuffers(1, &fb.color);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, fb.color);
  gl_.RenderbufferStorage(GL_RENDERBUFFER, t == Target::rgba32f ? GL_RGBA32F : GL_RGBA8, w, h);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fb.color);
  gl_.GenRenderbuffers(1, &fb.depth);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, fb.depth);
  gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fb.depth);
  const GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%04X", status);
    throw EnvironmentError(std::string("the driver cannot render to a ") + target_name(t) + " " +
                           std::to_string(w) + "x" + std::to_string(h) + " framebuffer (status " + buf + ")");
  }
  return targets_[key] = fb;
}

unsigned Renderer::attribute_buffer(Geometry& geo, const ProfileEntry& entry, const ref::Scene& scene) {
  const auto key = std::make_pair(static_cast<int>(entry.quantity), entry.components);
  if (auto it = geo.attributes.find(key); it != geo.attributes.end()) return it->second;
  const std::vector<float> data = supply_attribute(entry, scene);
  GLuint buf = 0;
  gl_.GenBuffers(1, &buf);
  gl_.BindBuffer(GL_ARRAY_BUFFER, buf);
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
  return geo.attributes[key] = buf;
}

unsigned Renderer::white_texture() {
  if (white_) return white_;
  const unsigned char white[4] = {255, 255, 255, 255};
  gl_.GenTextures(1, &white_);
  gl_.BindTexture(GL_TEXTURE_2D, white_);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, 1, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, white);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return white_;
}

void Renderer::draw_pass(unsigned program, const std::vector<ActiveVar>& attrs, const std::vector<ActiveVar>& unis,
                         const std::vector<UniformBlock>& blocks, const Profile& profile, const ref::Scene& scene,
                         Geometry& geo) {
  gl_.UseProgram(program);
  std::vector<std::vector<unsigned char>> block_data(blocks.size());
  for (const UniformBlock& b : blocks) block_data[static_cast<std::size_t>(b.index)].assign(static_cast<std::size_t>(std::max(b.size, 0)), 0);
  std::vector<std::string> names;
  for (const ActiveVar& u : unis) names.push_back(u.name);
  const std::optional<LightsApart> apart =
      lights_apart(profile, names) ? std::optional<LightsApart>(split_lights(scene)) : std::nullopt;
  for (const ActiveVar& u : unis) {
    int element = 0;
    const ProfileEntry* e = profile.find(u.name, &element);
    if (!e) continue;
    // Arrays (one element per light): the case's lights, then dark lights to the active size. A
    // shader whose active array is shorter than the case's lights reads fewer lights than it
    // must: the image shows it. An element of an array of structs takes its own light's value.
    const std::size_t size = static_cast<std::size_t>(std::max(u.size, 1));
    Supplied s = supply_entry(*e, scene, static_cast<std::size_t>(element) + size, apart ? &*apart : nullptr);
    const int per = u.type == GL_FLOAT_VEC2 ? 2 : u.type == GL_FLOAT_VEC3 ? 3 : u.type == GL_FLOAT_VEC4 ? 4
                    : u.type == GL_FLOAT_MAT3 ? 9 : u.type == GL_FLOAT_MAT4 ? 16 : 1;
    const std::size_t first = static_cast<std::size_t>(element) * static_cast<std::size_t>(per);
    std::vector<float> d(size * static_cast<std::size_t>(per), 0.0f);
    for (std::size_t i = 0; i < d.size() && first + i < s.data.size(); ++i) d[i] = s.data[first + i];
    if (u.block >= 0 && static_cast<std::size_t>(u.block) < block_data.size()) {
      // Into the block's buffer at GL's offsets (std140 or not); matrices by column unless row_major
      std::vector<unsigned char>& buf = block_data[static_cast<std::size_t>(u.block)];
      const auto put = [&](std::size_t at, const void* src, std::size_t n) {
        if (at + n <= buf.size()) std::memcpy(buf.data() + at, src, n);
      };
      for (std::size_t k = 0; k < size; ++k) {
        const std::size_t base = static_cast<std::size_t>(u.offset) + k * static_cast<std::size_t>(std::max(u.array_stride, 0));
        const float* x = d.data() + k * static_cast<std::size_t>(per);
        if (u.type == GL_FLOAT_MAT3 || u.type == GL_FLOAT_MAT4) {
          const int n = u.type == GL_FLOAT_MAT3 ? 3 : 4;
          for (int c = 0; c < n; ++c)
            for (int r = 0; r < n; ++r) {
              const std::size_t major = static_cast<std::size_t>(u.row_major ? r : c), minor = static_cast<std::size_t>(u.row_major ? c : r);
              put(base + major * static_cast<std::size_t>(u.matrix_stride) + minor * 4, &x[c * n + r], 4);
            }
        } else if (u.type == GL_INT || u.type == GL_BOOL) {
          const std::int32_t i = static_cast<std::int32_t>(x[0]);
          put(base, &i, 4);
        } else {
          put(base, x, static_cast<std::size_t>(per) * 4);
        }
      }
      continue;
    }
    const auto n = static_cast<GLsizei>(size);
    switch (u.type) {
      case GL_INT:
      case GL_BOOL: {
        const GLint i = static_cast<GLint>(d[0]);
        gl_.Uniform1iv(u.location, 1, &i);
        break;
      }
      case GL_SAMPLER_2D: {
        gl_.ActiveTexture(GL_TEXTURE0);
        gl_.BindTexture(GL_TEXTURE_2D, white_texture());
        const GLint unit = 0;
        gl_.Uniform1iv(u.location, 1, &unit);
        break;
      }
      case GL_FLOAT: gl_.Uniform1fv(u.location, n, d.data()); break;
      case GL_FLOAT_VEC2: gl_.Uniform2fv(u.location, n, d.data()); break;
      case GL_FLOAT_VEC3: gl_.Uniform3fv(u.location, n, d.data()); break;
      case GL_FLOAT_VEC4: gl_.Uniform4fv(u.location, n, d.data()); break;
      case GL_FLOAT_MAT3: gl_.UniformMatrix3fv(u.location, 1, GL_FALSE, d.data()); break;
      case GL_FLOAT_MAT4: gl_.UniformMatrix4fv(u.location, 1, GL_FALSE, d.data()); break;
      default: break;
    }
  }
  for (const UniformBlock& b : blocks) {
    GLuint buf = 0;
    const auto& bytes = block_data[static_cast<std::size_t>(b.index)];
    gl_.GenBuffers(1, &buf);
    gl_.BindBuffer(GL_UNIFORM_BUFFER, buf);
    gl_.BufferData(GL_UNIFORM_BUFFER, static_cast<GLsizeiptr>(bytes.size()), bytes.data(), GL_STATIC_DRAW);
    gl_.UniformBlockBinding(program, static_cast<GLuint>(b.index), static_cast<GLuint>(b.index));
    gl_.BindBufferBase(GL_UNIFORM_BUFFER, static_cast<GLuint>(b.index), buf);
    geo.uniform_buffers.push_back(buf);
  }
  std::vector<GLint> enabled;
  for (const ActiveVar& a : attrs) {
    const ProfileEntry* e = profile.find(a.name);
    if (!e || a.location < 0) continue;
    ProfileEntry entry = *e;
    if (entry.quantity == Quantity::color) {
      // Three floats (alpha = 1), unless the case gives an alpha of its own
      bool alpha = false;
      for (const auto& c : scene.mesh.colors) alpha = alpha || c.a != 1.0;
      if (scene.mesh.colors.empty()) alpha = scene.material.alpha != 1.0;
      if (alpha) entry.components = 4;
    }
    gl_.BindBuffer(GL_ARRAY_BUFFER, attribute_buffer(geo, entry, scene));
    gl_.VertexAttribPointer(static_cast<GLuint>(a.location), entry.components, GL_FLOAT, GL_FALSE, 0, nullptr);
    gl_.EnableVertexAttribArray(static_cast<GLuint>(a.location));
    enabled.push_back(a.location);
  }
  if (!geo.indices) {
    gl_.GenBuffers(1, &geo.indices);
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, geo.indices);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(scene.mesh.indices.size() * sizeof(std::uint32_t)),
                   scene.mesh.indices.data(), GL_STATIC_DRAW);
  }
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, geo.indices);
  gl_.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(scene.mesh.indices.size()), GL_UNSIGNED_INT, nullptr);
  for (GLint loc : enabled) gl_.DisableVertexAttribArray(static_cast<GLuint>(loc));
  gl_.BindBuffer(GL_ARRAY_BUFFER, 0);
}

Frame Renderer::draw(const Program& prog, const Profile& profile, const ref::Scene& scene, Target target,
                     bool coverage) {
  const auto t0 = Clock::now();
  const int w = scene.width, h = scene.height;
  const Target_& fb = framebuffer(w, h, target);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fb.fbo);
  gl_.Viewport(0, 0, w, h);
  gl_.Disable(GL_DITHER);
  gl_.Disable(GL_BLEND);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LESS);
  gl_.FrontFace(GL_CCW);
  if (scene.cull == ref::CullMode::none) {
    gl_.Disable(GL_CULL_FACE);
  } else {
    gl_.Enable(GL_CULL_FACE);
    gl_.CullFace(scene.cull == ref::CullMode::back ? GL_BACK : GL_FRONT);
  }
  const auto clear = [&](float r, float g, float b, float a) {
    gl_.ClearColor(r, g, b, a);
    gl_.ClearDepthf(1.0f);
    gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  };
  const auto read = [&](Image& img) {
    img = Image(w, h);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<float> rows(img.rgba.size());
    if (target == Target::rgba32f) {
      gl_.ReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, rows.data());
    } else {
      std::vector<unsigned char> bytes(rows.size());
      gl_.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
      for (std::size_t i = 0; i < bytes.size(); ++i) rows[i] = static_cast<float>(bytes[i]) / 255.0f;
    }
    // GL's row 0 is the bottom one; images are top row first.
    const std::size_t stride = 4 * static_cast<std::size_t>(w);
    for (int y = 0; y < h; ++y)
      std::copy_n(&rows[static_cast<std::size_t>(h - 1 - y) * stride], stride, img.at(0, y));
  };
  const auto& c = scene.clear_color;
  clear(static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b), static_cast<float>(c.a));
  Geometry geo;
  draw_pass(prog.id, prog.attributes, prog.uniforms, prog.blocks, profile, scene, geo);
  Frame frame;
  read(frame.color);
  // Coverage pass: the same vertex shader, a constant fragment shader
  if (coverage) {
    clear(0.0f, 0.0f, 0.0f, 0.0f);
    draw_pass(prog.coverage_id, prog.coverage_attributes, prog.coverage_uniforms, prog.coverage_blocks, profile, scene, geo);
    Image cov;
    read(cov);
    frame.covered.resize(cov.pixels());
    for (std::size_t i = 0; i < cov.pixels(); ++i) frame.covered[i] = cov.rgba[4 * i] > 0.5f ? 1 : 0;
  }
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  for (const auto& [key, buf] : geo.attributes) gl_.DeleteBuffers(1, &buf);
  gl_.DeleteBuffers(1, &geo.indices);
  for (unsigned b : geo.uniform_buffers) gl_.DeleteBuffers(1, &b);
  const GLenum err = gl_.GetError();
  if (err != GL_NO_ERROR) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%04X", err);
    throw EnvironmentError(std::string("GL error ") + buf + " while drawing");
  }
  frame.draw_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return frame;
}

}  // namespace shadecheck
