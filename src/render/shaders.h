/* shaders.h - the GLSL sources of shaders/, embedded at build time (private). */
#ifndef HOOKSWIM_RENDER_SHADERS_H
#define HOOKSWIM_RENDER_SHADERS_H

/* The text of shaders/<name> as it was at build time, NULL if there is no such file. */
const char *hs_shader_embedded(const char *name);

#endif
