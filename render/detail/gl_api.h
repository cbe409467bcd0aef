#pragma once
//! \file The OpenGL 3.3 core entry points the renderer uses, loaded through eglGetProcAddress.
//!
//! We never link against a GL library's exported symbols: under libglvnd the exported functions
//! only reach the right driver once a context is current, and core-profile functions beyond
//! OpenGL 1.x are not exported at all, so every function is fetched at run time.

#include <GL/glcorearb.h>

namespace oris::render::detail {

// One line per function: the glcorearb.h pointer type and the GL name without its "gl" prefix.
// The list is expanded twice (members, loader) so the two can never drift apart.
#define ORIS_GL_FUNCTIONS(X)                                              \
    X(PFNGLGETERRORPROC, GetError)                                        \
    X(PFNGLGETSTRINGPROC, GetString)                                      \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                                  \
    X(PFNGLVIEWPORTPROC, Viewport)                                        \
    X(PFNGLCLEARCOLORPROC, ClearColor)                                    \
    X(PFNGLCLEARPROC, Clear)                                              \
    X(PFNGLENABLEPROC, Enable)                                            \
    X(PFNGLDISABLEPROC, Disable)                                          \
    X(PFNGLDEPTHFUNCPROC, DepthFunc)                                      \
    X(PFNGLDEPTHMASKPROC, DepthMask)                                      \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                  \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                    \
    X(PFNGLREADBUFFERPROC, ReadBuffer)                                    \
    X(PFNGLDRAWBUFFERPROC, DrawBuffer)                                    \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                    \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                              \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                    \
    X(PFNGLBUFFERDATAPROC, BufferData)                                    \
    X(PFNGLBUFFERSUBDATAPROC, BufferSubData)                              \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                          \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                    \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                          \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)          \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                  \
    X(PFNGLVERTEXATTRIBIPOINTERPROC, VertexAttribIPointer)                \
    X(PFNGLCREATESHADERPROC, CreateShader)                                \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                              \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                  \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                        \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                              \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                  \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                      \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                              \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                    \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                    \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                        \
    X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                    \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                                      \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                      \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                          \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                    \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                          \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                        \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                  \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                        \
    X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                  \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)          \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)            \
    X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                          \
    X(PFNGLDRAWELEMENTSPROC, DrawElements)                                \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)

//! Function table; call as `gl.Clear(...)`. Filled by load_gl(), which throws if any is missing.
struct GlApi {
#define ORIS_GL_MEMBER(type, name) type name = nullptr;
    ORIS_GL_FUNCTIONS(ORIS_GL_MEMBER)
#undef ORIS_GL_MEMBER
};

//! Loads every entry point of GlApi. \throw std::runtime_error naming the first missing one.
GlApi load_gl();

}  // namespace oris::render::detail
