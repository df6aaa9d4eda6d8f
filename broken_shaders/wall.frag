#version 330 core
// The wall z = 0: a grid of lines u_spacing apart (every 5th one stronger), filtered
// analytically.  fwidth gives the grid period in pixels; each line's coverage of the
// pixel is a box filter of its width; where cells shrink below a few pixels the lines
// fade into their mean coverage, which is what a perfect filter converges to, so
// nothing aliases into moire however grazing the view.
in vec3 v_world;
uniform vec3 u_wall;       // linear RGB (the renderer converts the sRGB style colours)
uniform vec3 u_grid;       // linear RGB
uniform vec3 u_background; // linear RGB
uniform vec3 u_centre;     // world point the fade is centred on
uniform vec2 u_fade;       // start and end distance of the fade into the background
uniform float u_spacing;   // abar
uniform vec3 u_key;
out vec4 o_colour;

// Coverage in [0, 1] of lines of width `px` pixels at the integers of coord, whose
// screen-space derivative width is fw (cells per pixel).
float lines(vec2 coord, vec2 fw, float px)
{
    vec2 d = abs(fract(coord + 0.5) - 0.5) / fw; // distance to the nearest line, pixels
    vec2 cov = clamp(0.5 * px + 0.5 - d, 0.0, 1.0);
    float l = max(cov.x, cov.y);
    vec2 mean = clamp(px * fw, 0.0, 1.0);         // fraction of a cell the lines cover
    float m = mean.x + mean.y - mean.x * mean.y;
    return mix(l, m, smoothstep(0.12, 0.45, max(fw.x, fw.y)));
}

void main()
{
    vec2 c = v_world.xy / u_spacing;
    vec2 fw = max(fwidth(c), vec2(1e-6));
    float minor = lines(c, fw, 1.0);
    float major = lines(0.2 * c, 0.2 * fw, 1.4);
    float g = max(0.35 * minor, 0.75 * major);
    vec3 lit = mix(u_wall, u_grid, g) * (0.55 + 0.45 * max(u_key.z, 0.0));
    float fog = smoothstep(u_fade.x, u_fade.y, length(v_world.xy - u_centre.xy));
    o_colour = vec4(pow(mix(lit, u_background, fog), vec3(1.0 / 2.2)), 1.0);
}
