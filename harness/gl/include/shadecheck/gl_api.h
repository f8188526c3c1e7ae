// The GL entry points the harness uses, loaded through the current backend's GetProcAddress.
// One table per context: OSMesa and EGL each bring their own libGL dispatch, so nothing links
// libGL or libOSMesa directly and both backends live in one binary.
#pragma once

// Prototypes are declared only to name their types (decltype); nothing links libGL.
#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>

namespace shadecheck::gl {

#define SHADECHECK_GL_FUNCTIONS(X)                                                  \
  X(GetString)                                                  \
  X(GetStringi)                                                \
  X(GetIntegerv)                                              \
  X(GetError)                                                    \
  X(Viewport)                                                    \
  X(ClearColor)                                                \
  X(ClearDepthf)                                              \
  X(Clear)                                                          \
  X(Enable)                                                        \
  X(Disable)                                                      \
  X(DepthFunc)                                                  \
  X(CullFace)                                                    \
  X(FrontFace)                                                  \
  X(ReadPixels)                                                \
  X(PixelStorei)                                              \
  X(Finish)                                                        \
  X(CreateShader)                                            \
  X(ShaderSource)                                            \
  X(CompileShader)                                          \
  X(GetShaderiv)                                              \
  X(GetShaderInfoLog)                                    \
  X(DeleteShader)                                            \
  X(CreateProgram)                                          \
  X(AttachShader)                                            \
  X(LinkProgram)                                              \
  X(GetProgramiv)                                            \
  X(GetProgramInfoLog)                                  \
  X(DeleteProgram)                                          \
  X(UseProgram)                                                \
  X(GetActiveUniform)                                    \
  X(GetActiveAttrib)                                      \
  X(GetUniformLocation)                                \
  X(GetAttribLocation)                                  \
  X(Uniform1fv)                                                \
  X(Uniform2fv)                                                \
  X(Uniform3fv)                                                \
  X(Uniform4fv)                                                \
  X(Uniform1iv)                                                \
  X(UniformMatrix3fv)                                    \
  X(UniformMatrix4fv)                                    \
  X(GenBuffers)                                                \
  X(BindBuffer)                                                \
  X(BufferData)                                                \
  X(DeleteBuffers)                                          \
  X(VertexAttribPointer)                              \
  X(EnableVertexAttribArray)                      \
  X(DisableVertexAttribArray)                    \
  X(VertexAttrib4f)                                        \
  X(GenFramebuffers)                                      \
  X(BindFramebuffer)                                      \
  X(FramebufferRenderbuffer)                      \
  X(CheckFramebufferStatus)                        \
  X(DeleteFramebuffers)                                \
  X(GenRenderbuffers)                                    \
  X(BindRenderbuffer)                                    \
  X(RenderbufferStorage)                              \
  X(DeleteRenderbuffers)                              \
  X(DrawElements)                                            \
  X(DrawArrays)                                                \
  X(GenTextures)                                              \
  X(BindTexture)                                              \
  X(TexImage2D)                                                \
  X(TexParameteri)                                          \
  X(ActiveTexture)                                          \
  X(DeleteTextures)

// Optional: present in desktop GL 3.0+ (uniform blocks: 3.1+) and GLES 3.0, absent in GLES 2.0.
#define SHADECHECK_GL_OPTIONAL(X)                                                   \
  X(GenVertexArrays)                                      \
  X(BindVertexArray)                                      \
  X(DeleteVertexArrays)                                \
  X(GetActiveUniformsiv)                              \
  X(GetActiveUniformBlockiv)                      \
  X(UniformBlockBinding)                              \
  X(BindBufferBase)

struct Api {
#define SHADECHECK_GL_MEMBER(name) decltype(&::gl##name) name = nullptr;
  SHADECHECK_GL_FUNCTIONS(SHADECHECK_GL_MEMBER)
  SHADECHECK_GL_OPTIONAL(SHADECHECK_GL_MEMBER)
#undef SHADECHECK_GL_MEMBER
};

using ProcLoader = void* (*)(const char* name, void* user);

// Loads every entry point; returns the empty string on success, or the name of the first
// required entry point that the driver does not provide.
std::string load(Api& api, ProcLoader loader, void* user);

}  // namespace shadecheck::gl
