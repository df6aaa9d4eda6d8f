#version 330 core
// Body and tubes.  u_shadow = 1: the vertex is projected along the key light onto the
// wall z = 0 (lifted by u_lift so that it wins the depth test against the wall).
layout(location = 0) in vec3 a_pos;    // world, abar
layout(location = 1) in vec3 a_normal; // world, unit
layout(location = 2) in float a_alpha;  // opacity (the fading path; 1 elsewhere)
uniform mat4 u_view_proj;
uniform vec3 u_key;       // unit vector towards the key light
uniform int u_shadow;
uniform float u_lift;
out vec3 v_world;
out vec3 v_normal;
out float v_alpha;
void main()
{
    vec3 p = a_pos;
    if (u_shadow != 0)
        p = vec3(p.xy - u_key.xy * (max(p.z, 0.0) / u_key.z), u_lift);
    v_world = p;
    v_normal = a_normal;
    v_alpha = a_alpha;
    gl_Position = u_view_proj * vec4(p, 1.0);
}
