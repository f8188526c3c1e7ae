// The GL side, common to every backend: build programs, check and bind their interface through a
// profile, draw a scene into an offscreen framebuffer, read it back.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <algorithm>
#include <string>
#include <vector>

#include "shadecheck/backend.h"
#include "shadecheck/errors.h"
#include "shadecheck/image.h"
#include "shadecheck/profile.h"
#include "shadecheck/reference/scene.h"

namespace shadecheck {

// Lines the harness inserted into a shader (#defines after the #version line), so that the
// driver's line numbers can be mapped back to the file's.
// A shader extracted from a page also carries, per line of its text, the page's line it came
// from (the pieces of a '...\n' + '...' concatenation stand on lines of their own, with comment
// lines between them).
struct LineMap {
  int inserted_after = 0;  // the file's line after which they stand (0: at the top)
  int inserted = 0;        // how many
  std::vector<int> file_lines;  // empty: the text's line k is the file's line k
  [[nodiscard]] int to_file(int line) const {
    int text_line = line;
    if (line > inserted_after) text_line = line <= inserted_after + inserted ? inserted_after : line - inserted;
    if (file_lines.empty() || text_line < 1) return text_line;
    return file_lines[static_cast<std::size_t>(std::min<int>(text_line, static_cast<int>(file_lines.size()))) - 1];
  }
};

struct ShaderFile {
  std::string path;  // as the user named it; used in every message
  std::string text;
  LineMap lines;
  ShaderFile() = default;
  ShaderFile(std::string p, std::string t, LineMap l = {}) : path(std::move(p)), text(std::move(t)), lines(l) {}
};

// A shader file as a user names it (check, the C++ API); InputError naming it when it is not a
// readable file.
ShaderFile read_shader_file(const std::string& path);

// A shader that does not compile or link, or whose interface the profile cannot bind. Bad input
// of the shader's, carrying the verdict it earns.
class ShaderError : public InputError {
 public:
  enum class Kind { compile, link, interface };
  ShaderError(Kind kind, Diagnostic d, std::string log = {})
      : InputError(std::move(d)), kind_(kind), log_(std::move(log)) {}
  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] const std::string& log() const { return log_; }

 private:
  Kind kind_;
  std::string log_;
};

// A declared, active variable of a linked program.
struct ActiveVar {
  std::string name;
  unsigned type = 0;
  int size = 0;
  int location = -1;
  // A member of a uniform block (std140 or any other layout: GL's offsets are used)
  int block = -1;
  int offset = 0, array_stride = 0, matrix_stride = 0;
  bool row_major = false;
};

struct UniformBlock {
  int index = 0;
  int size = 0;  // bytes
};

struct Program {
  unsigned id = 0;
  unsigned coverage_id = 0;  // the same vertex shader with a constant fragment shader
  std::vector<ActiveVar> attributes, uniforms;
  std::vector<ActiveVar> coverage_attributes, coverage_uniforms;
  std::vector<UniformBlock> blocks, coverage_blocks;
  ShaderFile vertex, fragment;  // kept for declaration lines in messages
};

// The line of the text on which `name` is declared (a whole word on a line, comments skipped,
// that has `uniform`, or also `attribute` / `in` unless `uniforms_only`); 0 where none is.
int declaration_line(const std::string& text, const std::string& name, bool uniforms_only = false);

// Rewrites a driver's info log so that "0:12(5): error: ..." reads "shader.vert:12:5: error: ...".
std::string rewrite_info_log(const std::string& log, const std::string& path, const LineMap& lines = {});

// "#version 300 es" -> {300, true}; no directive -> {110, false} (desktop GLSL's default)
struct GlslVersion {
  int number = 110;
  bool es = false;
  bool declared = false;
};
GlslVersion glsl_version_of(const std::string& source);

struct Frame {
  Image color;                      // what the shader wrote, top row first
  std::vector<std::uint8_t> covered;  // 1 where GL produced a fragment (the coverage pass)
  double draw_seconds = 0.0;
};

class Renderer {
 public:
  explicit Renderer(Backend& backend);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Compiles and links (cached by source text); throws ShaderError.
  const Program& program(const ShaderFile& vertex, const ShaderFile& fragment);

  // Checks the program's interface against the profile: an unknown name or a wrong type is a
  // ShaderError (interface); a known quantity the case cannot supply is an InputError naming
  // `case_file`.
  void check_interface(const Program& prog, const Profile& profile, const ref::Scene& scene,
                       const std::string& case_file) const;

  // Draws the scene and reads the colour back; then, unless `coverage` is false, the coverage
  // pass (frame.covered stays empty without it).
  Frame draw(const Program& prog, const Profile& profile, const ref::Scene& scene, Target target, bool coverage = true);

  [[nodiscard]] const DriverInfo& info() const { return backend_.info(); }
  [[nodiscard]] double vertex_snap_px() const { return backend_.vertex_snap_px(); }
  [[nodiscard]] bool reduces_mediump() const { return backend_.reduces_mediump(); }

 private:
  struct Target_ {
    unsigned fbo = 0, color = 0, depth = 0;
  };
  unsigned compile(unsigned stage, const ShaderFile& given);
  unsigned link(unsigned vs, unsigned fs, const std::string& vs_path, const std::string& fs_path);
  const Target_& framebuffer(int w, int h, Target t);
  // The scene's vertex data in buffer objects, uploaded once per draw and shared by its passes.
  struct Geometry {
    std::map<std::pair<int, int>, unsigned> attributes;  // (quantity, components) -> buffer
    unsigned indices = 0;
    std::vector<unsigned> uniform_buffers;
  };
  unsigned attribute_buffer(Geometry& geo, const ProfileEntry& entry, const ref::Scene& scene);
  void draw_pass(unsigned program, const std::vector<ActiveVar>& attrs, const std::vector<ActiveVar>& unis,
                 const std::vector<UniformBlock>& blocks, const Profile& profile, const ref::Scene& scene, Geometry& geo);
  unsigned white_texture();

  Backend& backend_;
  const gl::Api& gl_;
  std::map<std::string, std::unique_ptr<Program>> programs_;
  std::map<std::tuple<int, int, int>, Target_> targets_;
  unsigned vao_ = 0;
  unsigned white_ = 0;  // the 1x1 white texture bound to white_texture samplers
};

}  // namespace shadecheck
