#version 330 core
// The flow plane (render.flow): unlit, a colour and opacity per vertex.
layout(location = 0) in vec3 a_pos;    // world, abar
layout(location = 1) in vec4 a_colour; // sRGB and opacity
uniform mat4 u_view_proj;
out vec4 v_colour;
void main()
{
    v_colour = a_colour;
    gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
