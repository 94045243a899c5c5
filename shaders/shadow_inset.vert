#version 450
// A shadow map shown small on screen (render::shadow::DebugView::ShadowMaps): a quad over
// `rect` (clip space), a triangle strip of four vertices.
layout(push_constant) uniform Inset {
    vec4 rect;  // x, y bottom-left; z, w top-right
    vec4 layer; // x array layer, y the share of the layer the view uses
} inset;

layout(location = 0) out vec2 v_uv;

void main() {
    vec2 corner = vec2(float(gl_VertexIndex & 1), float(gl_VertexIndex >> 1));
    // Row 0 of a map is its view's top: the top of the quad.
    v_uv = vec2(corner.x, 1.0 - corner.y) * inset.layer.y;
    gl_Position = vec4(mix(inset.rect.xy, inset.rect.zw, corner), 0.0, 1.0);
}
