/* gl_context.h - an off-screen OpenGL 3.3 core context, no display and no GPU needed.
 *
 * Two back ends behind one interface: OSMesa (Mesa's off-screen library, in Debian 12;
 * removed from Mesa in 25.1) and EGL on the surfaceless platform
 * (EGL_MESA_platform_surfaceless, its successor).  Both give llvmpipe on a machine
 * without a GPU, with identical pixels; EGL may pick a GPU where there is one.  The
 * context has no usable default framebuffer: draw into framebuffer objects.
 *
 * GL entry points are loaded through hs_gl_context_proc (the context's
 * get_proc_address), never by linking gl* symbols, so that libOSMesa's own GL exports
 * and libGL/libEGL's do not clash.
 *
 * llvmpipe raises floating-point exceptions internally: with FP traps enabled in the
 * process it dies of SIGFPE, and it leaves exception flags set.  Wrap every stretch of
 * GL work in hs_gl_fp_enter / hs_gl_fp_leave (this module's and render.h's calls do).
 */
#ifndef HOOKSWIM_GL_CONTEXT_H
#define HOOKSWIM_GL_CONTEXT_H

#include "hookswim/error.h"

#include <fenv.h>

typedef enum hs_gl_backend {
    HS_GL_AUTO = 0, /* OSMesa if built in and working, else EGL */
    HS_GL_OSMESA,
    HS_GL_EGL
} hs_gl_backend;

typedef struct hs_gl_context hs_gl_context;

/* A GL function pointer of unknown type, cast to the right PFN type by the caller. */
typedef void (*hs_gl_proc)(void);

/* Creates a 3.3 core context with `want`'s back end and makes it current on the calling
 * thread.  HS_EINPUT if that back end was not built in, HS_EFAIL if it does not work
 * here (the message says why; for auto, why each one failed).  Free with
 * hs_gl_context_free. */
hs_status hs_gl_context_create(hs_gl_backend want, hs_gl_context **out, hs_error *err);

/* Releases the context (NULL-safe). */
void hs_gl_context_free(hs_gl_context *c);

/* Makes c current on the calling thread again. */
hs_status hs_gl_context_make_current(hs_gl_context *c, hs_error *err);

/* The address of GL function `name` ("glDrawElements"), NULL if unknown. */
hs_gl_proc hs_gl_context_proc(const hs_gl_context *c, const char *name);

/* The back end in use (never HS_GL_AUTO) and GL_RENDERER / GL_VERSION strings. */
hs_gl_backend hs_gl_context_backend(const hs_gl_context *c);
const char *hs_gl_context_renderer(const hs_gl_context *c);
const char *hs_gl_context_version(const hs_gl_context *c);

/* "auto", "osmesa", "egl"; and the inverse (HS_EINPUT for anything else). */
const char *hs_gl_backend_name(hs_gl_backend b);
hs_status hs_gl_backend_parse(const char *s, hs_gl_backend *b, hs_error *err);

/* Whether a back end was compiled in (HS_GL_AUTO: any). */
int hs_gl_backend_built(hs_gl_backend b);

/* Floating-point guard: enter saves the FP environment and masks all traps; leave
 * discards the flags raised in between and restores the saved environment. */
typedef struct hs_fp_guard {
    fenv_t env;
} hs_fp_guard;
void hs_gl_fp_enter(hs_fp_guard *g);
void hs_gl_fp_leave(hs_fp_guard *g);

#endif
