// The bench's raw reference renderer (examples/support/raw_anchor.rs): the cheapest correct
// shading of the anchor scenes, as ../shared/bench/vkbench does it — one uniform block with the
// camera, a directional and exactly four point lights, Blinn-Phong per fragment.
#ifndef ANCHOR_GLSL
#define ANCHOR_GLSL

struct AnchorPoint {
    vec4 position_radius; // xyz position, w radius: (1 - d/r)² falloff
    vec4 color;           // rgb linear
};

layout(set = 0, binding = 0) uniform Anchor {
    mat4 view_projection;
    vec4 eye;
    vec4 direction;       // xyz: direction the light travels
    vec4 direction_color; // rgb linear; w: ambient factor
    AnchorPoint points[4];
} anchor;

#endif
