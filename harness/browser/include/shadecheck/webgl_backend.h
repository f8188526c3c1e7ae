// The browser backend: the harness's renderer draws through WebGL 2 in Debian's headless
// Chromium (ANGLE on SwiftShader by default, or on the machine's EGL), a GL implementation
// independent of Mesa's llvmpipe. The renderer is the one every backend uses (renderer.h): this
// backend gives it a GL function table whose calls travel, batched, over the DevTools protocol to
// a blank page that makes them on one WebGL 2 context (harness/browser/js/webgl_remote.js); a
// call that returns something (a compile status, a location, the pixels) ends its batch.
//
// WebGL 2 compiles GLSL ES 1.00 and 3.00; the library's shaders are written to compile as
// GLSL 1.10 and ES 1.00 alike. Drawing goes to framebuffer objects, RGBA8, or RGBA32F through
// EXT_color_buffer_float, never to the canvas (so no antialiasing, nothing composited).
//
// One such context per process, like OSMesa's current context.
#pragma once

#include <memory>
#include <string>

#include "shadecheck/backend.h"

namespace shadecheck {

// GL ES's 4 sub-pixel bits, WebGL's promise and SwiftShader's grid: a vertex lands up to half a
// step, 1/32 pixel, from where GL's arithmetic puts it, and SwiftShader interpolates from there
// (Backend::vertex_snap_px)
constexpr double kWebGlVertexSnapPx = 1.0 / 32.0;

// Starts the browser, opens the page, makes the context. EnvironmentError naming Debian's package
// where there is no browser, or what the browser said where it gives no WebGL 2 context.
std::unique_ptr<Backend> open_webgl(const BackendOptions& options);

// open_backend's backends and "browser"
std::unique_ptr<Backend> open_any_backend(const std::string& name, const BackendOptions& options);

}  // namespace shadecheck
