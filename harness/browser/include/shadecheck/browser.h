// Whole WebGL pages in a real browser (docs/grading.md, "Whole pages"): Debian's headless
// Chromium, driven over the DevTools protocol on a pipe (--remote-debugging-pipe: no port, no
// Node, nothing downloaded), opens a page from its folder and a script injected before the page's
// own records what the page hands WebGL in the frame asked for. The browser runs offline: every
// request the page makes is answered by the harness from the page's folder and the libraries
// supplied, or refused and named.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "shadecheck/image.h"

namespace shadecheck {

struct BrowserOptions {
  std::string chromium;               // the browser's program; empty: chromium-headless-shell on PATH
  std::string gl = "swiftshader";     // swiftshader (ANGLE on SwiftShader) | egl (ANGLE on the machine's EGL: Mesa)
  // Folders served at /lib/ when the page's own folder has no lib/ (the book's lib/ beside the
  // submission, or the one an assignment supplies); the first holding a file wins
  std::vector<std::string> lib_dirs;
  double timeout_seconds = 20.0;      // the whole capture, browser start included
  int frame = 1;                      // the frame captured: 1 = the first the page draws
  int settle_ms = 1500;               // after the load event: how long a page may take to draw
};

// The browser's program: `given`, or chromium-headless-shell / chromium on PATH. Throws
// EnvironmentError naming Debian's package where there is none.
std::string find_chromium(const std::string& given);

// What the page said and threw
struct ConsoleLine {
  std::string level;  // log | warning | error | exception
  std::string text;
  std::string file;   // relative to the page's folder, where the browser named one
  int line = 0;       // 1-based, 0 where unknown
};

struct CapturedUniform {
  std::string name;            // as GL names it: "u_LightColor", "u_Lights[2]"
  unsigned type = 0;           // GL_FLOAT_VEC3 ...
  std::vector<double> value;   // as GL holds it (gl.getUniform)
};

struct CapturedAttribute {
  std::string name;
  unsigned type = 0;           // as declared: GL_FLOAT_VEC4 ...
  int location = -1;
  bool enabled = false;        // an array (below) or the constant `current`
  int buffer = 0;              // id into PageCapture::buffers; 0: none bound
  int size = 4;
  unsigned component_type = 0; // GL_FLOAT, GL_UNSIGNED_BYTE ...
  bool normalized = false;
  int stride = 0;
  std::int64_t offset = 0;
  std::vector<double> current; // the generic value (4 numbers)
};

struct CapturedDraw {
  std::string kind;            // arrays | elements | drawArraysInstanced ... (not judged)
  unsigned mode = 0;
  std::int64_t first = 0, count = 0, offset = 0;
  unsigned index_type = 0;
  bool no_program = false;
  std::string vertex_source, fragment_source;
  std::vector<CapturedUniform> uniforms;
  std::vector<CapturedAttribute> attributes;
  int element_buffer = 0;
  bool framebuffer = false;    // drawn into a framebuffer object, not the canvas
  int viewport[4] = {0, 0, 0, 0};
  double clear_color[4] = {0, 0, 0, 0};
  bool depth_test = false, cull_face = false, blend = false, scissor = false;
  unsigned depth_func = 0, cull_mode = 0, front_face = 0;

  [[nodiscard]] const CapturedUniform* uniform(const std::string& name) const;
  [[nodiscard]] const CapturedAttribute* attribute(const std::string& name) const;
};

// How a page's capture ended: drawn, or why not
enum class PageStatus { drawn, js_exception, no_webgl, nothing_drawn, too_few_frames, timeout, browser_error };
const char* page_status_name(PageStatus s);

struct PageCapture {
  PageStatus status = PageStatus::browser_error;
  std::string message;                // one line: why this status
  std::string page;                   // the page, relative to the served folder
  std::vector<ConsoleLine> console;   // in order; exceptions among them (level "exception")
  std::vector<std::string> blocked;   // requests refused: outside the folders served, or not there
  std::vector<std::string> forced;    // context attributes the harness changed, in words
  std::vector<std::string> unsupported;  // draw calls seen that the harness does not judge
  std::string context_type;           // webgl | webgl2
  std::string renderer, version;      // GL's, as the page's context reports them
  std::string browser;                // the browser's product and version
  int frames = 0;
  std::vector<CapturedDraw> draws;    // of the frame asked for, in order
  std::map<int, std::vector<std::uint8_t>> buffers;  // the bytes of the buffers the draws read
  Image canvas;                       // the drawing buffer after the frame, top row first, [0, 1]
  std::vector<std::uint8_t> covered;  // 1 where a fragment of the frame's draws landed
  double seconds = 0.0;
};

// Opens `page` (a file under `root`, the folder served as the site's root) in the browser and
// captures frame `opt.frame`. Never throws for what the page does (its status says it); throws
// EnvironmentError where the browser cannot be started at all.
PageCapture capture_page(const std::string& page, const std::string& root, const BrowserOptions& opt);

// Parses the capture script's report (JSON) into `out`; throws std::runtime_error on a report
// the script cannot have written. What the fuzz target drives.
void parse_capture_report(const std::string& json, PageCapture& out);

}  // namespace shadecheck
