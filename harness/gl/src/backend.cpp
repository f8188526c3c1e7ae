#include <cstdio>
#include <regex>

#include "shadecheck/backend.h"
#include "shadecheck/errors.h"
#include "shadecheck/image.h"

namespace shadecheck {

const char* target_name(Target t) { return t == Target::rgba8 ? "rgba8" : "rgba32f"; }

DriverInfo query_driver(const gl::Api& api, std::string backend, std::string context) {
  const auto str = [&](GLenum e) {
    const auto* s = reinterpret_cast<const char*>(api.GetString(e));
    return std::string(s ? s : "");
  };
  DriverInfo info;
  info.backend = std::move(backend);
  info.context = std::move(context);
  info.vendor = str(GL_VENDOR);
  info.renderer = str(GL_RENDERER);
  info.version = str(GL_VERSION);
  info.glsl_version = str(GL_SHADING_LANGUAGE_VERSION);
  std::smatch m;
  if (std::regex_search(info.version, m, std::regex(R"(Mesa ([0-9][0-9.]*[0-9]))"))) info.mesa_version = m[1];
  return info;
}

std::unique_ptr<Backend> open_backend(const std::string& name, const BackendOptions& options) {
  if (name == "osmesa") return open_osmesa(options);
  if (name == "egl") return open_egl(options);
  throw EnvironmentError("unknown backend '" + name + "' (choose osmesa or egl)");
}

}  // namespace shadecheck
