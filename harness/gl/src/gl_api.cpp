#include "shadecheck/gl_api.h"

namespace shadecheck::gl {

std::string load(Api& api, ProcLoader loader, void* user) {
#define SHADECHECK_GL_LOAD(name)                                              \
  api.name = reinterpret_cast<decltype(&::gl##name)>(loader("gl" #name, user));                      \
  if (!api.name) return "gl" #name;
  SHADECHECK_GL_FUNCTIONS(SHADECHECK_GL_LOAD)
#undef SHADECHECK_GL_LOAD
#define SHADECHECK_GL_LOAD_OPTIONAL(name)                                     \
  api.name = reinterpret_cast<decltype(&::gl##name)>(loader("gl" #name, user));
  SHADECHECK_GL_OPTIONAL(SHADECHECK_GL_LOAD_OPTIONAL)
#undef SHADECHECK_GL_LOAD_OPTIONAL
  return {};
}

}  // namespace shadecheck::gl
