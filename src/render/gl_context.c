/* gl_context.c - OSMesa and EGL (surfaceless) back ends. */
#include "hookswim/gl_context.h"

#ifdef HS_HAVE_OSMESA
#include <GL/osmesa.h>
#endif
#ifdef HS_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#endif

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HS_GL_RENDERER 0x1F01
#define HS_GL_VERSION 0x1F02
typedef const unsigned char *(*get_string_fn)(unsigned int);

struct hs_gl_context {
    hs_gl_backend backend;
#ifdef HS_HAVE_OSMESA
    OSMesaContext osmesa;
    unsigned char osmesa_buf[4 * 4 * 4]; /* 4x4 RGBA: OSMesaMakeCurrent wants a buffer */
#endif
#ifdef HS_HAVE_EGL
    EGLDisplay dpy;
    EGLContext ctx;
#endif
    char renderer[128];
    char version[128];
};

void hs_gl_fp_enter(hs_fp_guard *g) { feholdexcept(&g->env); }

void hs_gl_fp_leave(hs_fp_guard *g)
{
    feclearexcept(FE_ALL_EXCEPT);
    fesetenv(&g->env);
}

const char *hs_gl_backend_name(hs_gl_backend b)
{
    switch (b) {
    case HS_GL_AUTO: return "auto";
    case HS_GL_OSMESA: return "osmesa";
    case HS_GL_EGL: return "egl";
    }
    return "?";
}

hs_status hs_gl_backend_parse(const char *s, hs_gl_backend *b, hs_error *err)
{
    for (int i = HS_GL_AUTO; i <= HS_GL_EGL; i++)
        if (s && !strcmp(s, hs_gl_backend_name((hs_gl_backend)i))) {
            *b = (hs_gl_backend)i;
            return HS_OK;
        }
    return hs_error_set(err, HS_EINPUT, "render.gl = '%s': expected auto, osmesa or egl", s ? s : "");
}

int hs_gl_backend_built(hs_gl_backend b)
{
    switch (b) {
#ifdef HS_HAVE_OSMESA
    case HS_GL_OSMESA: return 1;
#endif
#ifdef HS_HAVE_EGL
    case HS_GL_EGL: return 1;
#endif
    case HS_GL_AUTO: return 1;
    default: return 0;
    }
}

hs_gl_proc hs_gl_context_proc(const hs_gl_context *c, const char *name)
{
#ifdef HS_HAVE_OSMESA
    if (c->backend == HS_GL_OSMESA) return (hs_gl_proc)OSMesaGetProcAddress(name);
#endif
#ifdef HS_HAVE_EGL
    if (c->backend == HS_GL_EGL) return (hs_gl_proc)eglGetProcAddress(name);
#endif
    (void)c;
    (void)name;
    return NULL;
}

static void read_strings(hs_gl_context *c)
{
    get_string_fn gs = (get_string_fn)hs_gl_context_proc(c, "glGetString");
    const unsigned char *r = gs ? gs(HS_GL_RENDERER) : NULL, *v = gs ? gs(HS_GL_VERSION) : NULL;
    snprintf(c->renderer, sizeof c->renderer, "%s", r ? (const char *)r : "?");
    snprintf(c->version, sizeof c->version, "%s", v ? (const char *)v : "?");
}

#ifdef HS_HAVE_OSMESA
static hs_status create_osmesa(hs_gl_context *c, hs_error *err)
{
    const int attr[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                        OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                        OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    c->osmesa = OSMesaCreateContextAttribs(attr, NULL);
    if (!c->osmesa)
        return hs_error_set(err, HS_EFAIL, "osmesa: OSMesaCreateContextAttribs gave no 3.3 core context");
    c->backend = HS_GL_OSMESA;
    return hs_gl_context_make_current(c, err);
}
#endif

#ifdef HS_HAVE_EGL
static const char *egl_err(void)
{
    static _Thread_local char buf[32];
    snprintf(buf, sizeof buf, "EGL error 0x%04x", (unsigned)eglGetError());
    return buf;
}

static hs_status create_egl(hs_gl_context *c, hs_error *err)
{
    const char *ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!ext || !strstr(ext, "EGL_MESA_platform_surfaceless"))
        return hs_error_set(err, HS_EFAIL, "egl: no EGL_MESA_platform_surfaceless (client extensions: %s)",
                            ext ? ext : "none");
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_display) return hs_error_set(err, HS_EFAIL, "egl: no eglGetPlatformDisplayEXT");
    c->dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint major, minor;
    if (c->dpy == EGL_NO_DISPLAY || !eglInitialize(c->dpy, &major, &minor)) {
        c->dpy = EGL_NO_DISPLAY;
        return hs_error_set(err, HS_EFAIL, "egl: cannot initialise the surfaceless display (%s)", egl_err());
    }
    /* the default API is GLES; surfaceless lists no configs unless pbuffers are asked for */
    if (!eglBindAPI(EGL_OPENGL_API))
        return hs_error_set(err, HS_EFAIL, "egl: eglBindAPI(EGL_OPENGL_API) failed (%s)", egl_err());
    const EGLint cattr[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                            EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
    EGLConfig cfg;
    EGLint n = 0;
    if (!eglChooseConfig(c->dpy, cattr, &cfg, 1, &n) || n < 1)
        return hs_error_set(err, HS_EFAIL, "egl: no RGB8 OpenGL pbuffer config (%s)", egl_err());
    const EGLint xattr[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
    c->ctx = eglCreateContext(c->dpy, cfg, EGL_NO_CONTEXT, xattr);
    if (c->ctx == EGL_NO_CONTEXT)
        return hs_error_set(err, HS_EFAIL, "egl: no OpenGL 3.3 core context (%s)", egl_err());
    c->backend = HS_GL_EGL;
    return hs_gl_context_make_current(c, err);
}
#endif

hs_status hs_gl_context_make_current(hs_gl_context *c, hs_error *err)
{
    hs_fp_guard g;
    hs_gl_fp_enter(&g);
    hs_status st = HS_OK;
#ifdef HS_HAVE_OSMESA
    if (c->backend == HS_GL_OSMESA &&
        !OSMesaMakeCurrent(c->osmesa, c->osmesa_buf, GL_UNSIGNED_BYTE, 4, 4))
        st = hs_error_set(err, HS_EFAIL, "osmesa: OSMesaMakeCurrent failed");
#endif
#ifdef HS_HAVE_EGL
    if (c->backend == HS_GL_EGL && !eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, c->ctx))
        st = hs_error_set(err, HS_EFAIL, "egl: eglMakeCurrent without a surface failed (%s)", egl_err());
#endif
    hs_gl_fp_leave(&g);
    return st;
}

void hs_gl_context_free(hs_gl_context *c)
{
    if (!c) return;
    hs_fp_guard g;
    hs_gl_fp_enter(&g);
#ifdef HS_HAVE_OSMESA
    if (c->osmesa) {
        if (OSMesaGetCurrentContext() == c->osmesa) OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
        OSMesaDestroyContext(c->osmesa);
    }
#endif
#ifdef HS_HAVE_EGL
    if (c->dpy != EGL_NO_DISPLAY) {
        eglMakeCurrent(c->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (c->ctx != EGL_NO_CONTEXT) eglDestroyContext(c->dpy, c->ctx);
        eglTerminate(c->dpy);
        eglReleaseThread(); /* the per-thread state EGL keeps (else it leaks) */
    }
#endif
    hs_gl_fp_leave(&g);
    free(c);
}

static hs_status create_one(hs_gl_backend b, hs_gl_context **out, hs_error *err)
{
    *out = NULL;
    hs_gl_context *c = calloc(1, sizeof *c);
    if (!c) return hs_error_set(err, HS_ENOMEM, "gl: out of memory");
#ifdef HS_HAVE_EGL
    c->dpy = EGL_NO_DISPLAY;
    c->ctx = EGL_NO_CONTEXT;
#endif
    hs_status st = hs_error_set(err, HS_EINPUT, "gl: back end %s was not built in (render.gl)",
                                hs_gl_backend_name(b));
    hs_fp_guard g;
    hs_gl_fp_enter(&g); /* llvmpipe starts its threads here: they inherit the masked traps */
#ifdef HS_HAVE_OSMESA
    if (b == HS_GL_OSMESA) st = create_osmesa(c, err);
#endif
#ifdef HS_HAVE_EGL
    if (b == HS_GL_EGL) st = create_egl(c, err);
#endif
    if (st == HS_OK) read_strings(c);
    hs_gl_fp_leave(&g);
    if (st) {
        hs_gl_context_free(c);
        return st;
    }
    *out = c;
    return HS_OK;
}

hs_status hs_gl_context_create(hs_gl_backend want, hs_gl_context **out, hs_error *err)
{
    if (want != HS_GL_AUTO) return create_one(want, out, err);
    char first[sizeof err->msg] = "";
    hs_error e1 = {0};
    if (hs_gl_backend_built(HS_GL_OSMESA)) {
        if (create_one(HS_GL_OSMESA, out, &e1) == HS_OK) return HS_OK;
        snprintf(first, sizeof first, "%s", e1.msg);
    }
    hs_error e2 = {0};
    if (hs_gl_backend_built(HS_GL_EGL) && create_one(HS_GL_EGL, out, &e2) == HS_OK) return HS_OK;
    return hs_error_set(err, HS_EFAIL, "gl: no back end works here: %s%s%s", first,
                        first[0] && e2.msg[0] ? "; " : "", e2.msg);
}

hs_gl_backend hs_gl_context_backend(const hs_gl_context *c) { return c->backend; }
const char *hs_gl_context_renderer(const hs_gl_context *c) { return c->renderer; }
const char *hs_gl_context_version(const hs_gl_context *c) { return c->version; }
