#version 450
// The sky (render::sky): one triangle covering the screen at the far plane, carrying each
// corner's near and far points in world space (homogeneous: they interpolate linearly).
layout(push_constant) uniform SkyUniforms {
    mat4 inverse_view_projection;
    vec4 zenith;  // linear rgb
    vec4 horizon; // linear rgb
    vec4 ground;  // linear rgb
} sky;

layout(location = 0) out vec4 v_near;
layout(location = 1) out vec4 v_far;

void main() {
    vec2 ndc = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
    v_near = sky.inverse_view_projection * vec4(ndc, 0.0, 1.0);
    v_far = sky.inverse_view_projection * vec4(ndc, 1.0, 1.0);
    // Just inside the far plane: behind every surface, in front of the cleared depth (1).
    gl_Position = vec4(ndc, 1.0 - 1.0 / 1048576.0, 1.0);
}
