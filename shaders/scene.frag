#version 330 core
in vec3 v_world;
in vec3 v_normal;
in float v_alpha;
uniform vec3 u_colour;    // sRGB
uniform vec3 u_eye;       // world
uniform vec3 u_key;       // towards the key light, unit
uniform vec3 u_fill;      // towards the fill light, unit
uniform float u_shininess;
uniform int u_shadow;
uniform float u_shadow_alpha;
out vec4 o_colour;

vec3 to_linear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 to_srgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }

void main()
{
    if (u_shadow != 0) {
        o_colour = vec4(0.0, 0.0, 0.0, u_shadow_alpha);
        return;
    }
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye - v_world);
    if (dot(n, v) < 0.0) n = -n; // inside of a clipped tube end, seen through: light it anyway
    vec3 base = to_linear(u_colour);
    // sky/ground ambient: lighter from above, the wall's bounce from below
    float amb = mix(0.10, 0.22, 0.5 + 0.5 * n.z);
    float key = max(dot(n, u_key), 0.0);
    float fill = 0.35 * max(dot(n, u_fill), 0.0);
    vec3 h = normalize(u_key + v);
    float spec = key > 0.0 ? 0.45 * pow(max(dot(n, h), 0.0), u_shininess) : 0.0;
    float rim = 0.12 * pow(1.0 - max(dot(n, v), 0.0), 3.0);
    vec3 c = base * (amb + 0.95 * key + fill) + vec3(spec + rim);
    o_colour = vec4(to_srgb(c), v_alpha);
}
