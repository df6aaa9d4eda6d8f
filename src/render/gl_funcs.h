/* gl_funcs.h - the GL 3.3 core entry points the renderer uses, loaded through the
 * context's get_proc_address into a table (private to src/render). */
#ifndef HOOKSWIM_RENDER_GL_FUNCS_H
#define HOOKSWIM_RENDER_GL_FUNCS_H

#include <GL/glcorearb.h>

#define HS_GL_FUNCS(X)                                                                    \
    X(PFNGLGETERRORPROC, GetError)                                                        \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                                                  \
    X(PFNGLVIEWPORTPROC, Viewport)                                                        \
    X(PFNGLSCISSORPROC, Scissor)                                                          \
    X(PFNGLCOLORMASKPROC, ColorMask)                                                      \
    X(PFNGLCLEARCOLORPROC, ClearColor)                                                    \
    X(PFNGLCLEARSTENCILPROC, ClearStencil)                                                \
    X(PFNGLCLEARPROC, Clear)                                                              \
    X(PFNGLENABLEPROC, Enable)                                                            \
    X(PFNGLDISABLEPROC, Disable)                                                          \
    X(PFNGLDEPTHFUNCPROC, DepthFunc)                                                      \
    X(PFNGLDEPTHMASKPROC, DepthMask)                                                      \
    X(PFNGLBLENDFUNCPROC, BlendFunc)                                                      \
    X(PFNGLSTENCILFUNCPROC, StencilFunc)                                                  \
    X(PFNGLSTENCILOPPROC, StencilOp)                                                      \
    X(PFNGLSTENCILMASKPROC, StencilMask)                                                  \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                                  \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                                    \
    X(PFNGLREADBUFFERPROC, ReadBuffer)                                                    \
    X(PFNGLDRAWBUFFERPROC, DrawBuffer)                                                    \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                                          \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                    \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                          \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                            \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)                          \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                                        \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                                  \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                                        \
    X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                                  \
    X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample)            \
    X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)                                          \
    X(PFNGLCREATESHADERPROC, CreateShader)                                                \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                              \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                  \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                        \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                                \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                              \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                                \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                  \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                      \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                              \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                                    \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                    \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                                      \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                                                      \
    X(PFNGLUNIFORM2FPROC, Uniform2f)                                                      \
    X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                                    \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                        \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                          \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                    \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                          \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                                    \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                              \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                                    \
    X(PFNGLBUFFERDATAPROC, BufferData)                                                    \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                                  \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                          \
    X(PFNGLDRAWELEMENTSPROC, DrawElements)                                                \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)                                                    \
    X(PFNGLFINISHPROC, Finish)

typedef struct hs_gl {
#define HS_GL_FIELD(type, name) type name;
    HS_GL_FUNCS(HS_GL_FIELD)
#undef HS_GL_FIELD
} hs_gl;

#endif
